// What the figure examples share: their command line, the headless rendering of their variants
// into PNG files, and a key that switches between the variants of an osg::Switch.
#pragma once

#include <osgTrilinear/Headless>

#include <osg/Switch>
#include <osgDB/FileUtils>
#include <osgGA/GUIEventHandler>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace examples
{

/** --headless <folder> and --size WxH. */
struct Arguments
{
    bool headless = false;
    std::string folder;
    int width = 800, height = 600;
};

/** Parses the common arguments; false (after printing the usage) on anything else. */
inline bool parseArguments(int argc, char** argv, Arguments& args)
{
    for (int a = 1; a < argc; ++a)
    {
        if (!std::strcmp(argv[a], "--headless") && a + 1 < argc)
        {
            args.headless = true;
            args.folder = argv[++a];
        }
        else if (!(!std::strcmp(argv[a], "--size") && a + 1 < argc &&
                   std::sscanf(argv[++a], "%dx%d", &args.width, &args.height) == 2 &&
                   args.width > 0 && args.height > 0))
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH]\n", argv[0]);
            return false;
        }
    }
    return true;
}

/** Renders each (file name, scene) into folder with one headless viewer; 0 on success. */
inline int renderVariants(const char* program, const osgTrilinear::RenderOptions& options,
                          const std::string& folder,
                          const std::vector<std::pair<std::string, osg::Node*>>& variants)
{
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "%s: cannot create %s\n", program, folder.c_str());
        return 1;
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = new osgTrilinear::HeadlessViewer(options);
    if (!viewer->valid())
        return 1;
    // OSGTRILINEAR_HEADLESS=egl|osmesa picks the backend; say which one renders.
    std::printf("%s: headless %s\n", program, viewer->getContext()->describe().c_str());
    for (const auto& [name, node] : variants)
    {
        const auto start = std::chrono::steady_clock::now();
        viewer->setSceneData(node);
        const osgTrilinear::FrameCapture frame = viewer->renderFrame();
        const std::string path = folder + "/" + name;
        if (!frame.drawn || !frame.color.valid() ||
            !osgTrilinear::writePNG(frame.color.get(), path))
        {
            std::fprintf(stderr, "%s: could not render %s\n", program, path.c_str());
            return 1;
        }
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("wrote %s (%dx%d, %.0f ms)\n", path.c_str(), options.width, options.height, ms);
    }
    return 0;
}

/** A key that shows the next child of a switch, printing its label. */
class SwitchHandler : public osgGA::GUIEventHandler
{
public:
    SwitchHandler(osg::Switch* variants, int key, std::vector<std::string> labels,
                  std::string usage)
        : _variants(variants), _key(key), _labels(std::move(labels)), _usage(std::move(usage))
    {
    }

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getKey() != _key)
            return false;
        unsigned int on = 0;
        while (on < _variants->getNumChildren() && !_variants->getValue(on))
            ++on;
        const unsigned int next = (on + 1) % _variants->getNumChildren();
        _variants->setSingleChildOn(next);
        if (next < _labels.size())
            std::printf("%s\n", _labels[next].c_str());
        return true;
    }

    void getUsage(osg::ApplicationUsage& usage) const override
    {
        usage.addKeyboardMouseBinding(std::string(1, char(_key)), _usage);
    }

private:
    osg::ref_ptr<osg::Switch> _variants;
    int _key;
    std::vector<std::string> _labels;
    std::string _usage;
};

} // namespace examples
