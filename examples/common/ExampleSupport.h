// SPDX-License-Identifier: MIT
// What the examples share: their command line, the headless rendering of their variants into
// PNG files, the interactive viewer, and a key that switches between the variants of an
// osg::Switch.
#pragma once

#include "ExampleScenes.h"

#include <osgTrilinear/headless/Headless>

#include <osg/Switch>
#include <osgDB/FileUtils>
#include <osgGA/GUIEventHandler>
#include <osgGA/TrackballManipulator>
#include <osgViewer/Viewer>
#include <osgViewer/ViewerEventHandlers>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <optional>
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

/** An example's own option at argv[a]: true when it took it (a then at its last value). */
using ExtraOption = std::function<bool(int argc, char** argv, int& a)>;

/** Parses the common arguments and, with extra, the example's own (extraUsage says which);
 *  false (after printing the usage) on anything else. */
inline bool parseArguments(int argc, char** argv, Arguments& args,
                           const ExtraOption& extra = nullptr, const char* extraUsage = "")
{
    for (int a = 1; a < argc; ++a)
    {
        bool ok = true;
        if (!std::strcmp(argv[a], "--headless") && a + 1 < argc)
        {
            args.headless = true;
            args.folder = argv[++a];
        }
        else if (!std::strcmp(argv[a], "--size"))
            ok = a + 1 < argc && std::sscanf(argv[++a], "%dx%d", &args.width, &args.height) == 2 &&
                 args.width > 0 && args.height > 0;
        else
            ok = extra && extra(argc, argv, a);
        if (!ok)
        {
            std::fprintf(stderr, "usage: %s [--headless <folder>] [--size WxH]%s%s\n", argv[0],
                         *extraUsage ? " " : "", extraUsage);
            return false;
        }
    }
    return true;
}

/** Whether a display exists; without one, says to use --headless. */
inline bool hasDisplay(const char* program)
{
    if (std::getenv("DISPLAY"))
        return true;
    std::fprintf(stderr, "%s: no display; use --headless <folder>\n", program);
    return false;
}

/** One picture of renderVariants(). */
struct Variant
{
    Variant(std::string f, osg::Node* s, std::function<void()> b = nullptr, std::string n = "")
        : file(std::move(f)), scene(s), before(std::move(b)), note(std::move(n))
    {
    }

    std::string file; ///< the PNG's name in the folder
    osg::Node* scene;
    std::function<void()> before;                     ///< changes to the scene before its frame
    std::string note;                                 ///< said after the file name
    const osgTrilinear::RenderOptions* own = nullptr; ///< its own viewer with these options
    /** The frame's simulation time (seconds); unset: the viewer's clock (or frameTimeStep). */
    std::optional<double> time;
};

/** Renders each variant into folder with one headless viewer (a variant with its own options
 *  gets its own); the pictures go to images when given. 0 on success. */
inline int renderVariants(const char* program, const osgTrilinear::RenderOptions& options,
                          const std::string& folder, const std::vector<Variant>& variants,
                          std::vector<osg::ref_ptr<osg::Image>>* images = nullptr)
{
    if (!osgDB::makeDirectory(folder))
    {
        std::fprintf(stderr, "%s: cannot create %s\n", program, folder.c_str());
        return 1;
    }
    osg::ref_ptr<osgTrilinear::HeadlessViewer> shared;
    osg::Node* sharedScene = nullptr; // what the shared viewer shows
    bool described = false;
    for (const Variant& v : variants)
    {
        const auto start = std::chrono::steady_clock::now();
        osg::ref_ptr<osgTrilinear::HeadlessViewer> viewer = v.own ? nullptr : shared;
        if (!viewer)
        {
            viewer = new osgTrilinear::HeadlessViewer(v.own ? *v.own : options);
            if (!viewer->valid())
                return 1;
            if (!v.own)
                shared = viewer;
        }
        // OSGTRILINEAR_HEADLESS=egl|osmesa picks the backend; say which one renders.
        if (!described)
            std::printf("%s: headless %s\n", program, viewer->getContext()->describe().c_str());
        described = true;
        if (v.own || sharedScene != v.scene)
            viewer->setSceneData(v.scene);
        if (!v.own)
            sharedScene = v.scene;
        if (v.before)
            v.before();
        const osgTrilinear::FrameCapture frame =
            v.time ? viewer->renderFrame(*v.time) : viewer->renderFrame();
        const std::string path = folder + "/" + v.file;
        if (!frame.drawn || !frame.color.valid())
        {
            std::fprintf(stderr, "%s: could not render %s\n", program, path.c_str());
            return 1;
        }
        if (!osgTrilinear::writePNG(frame.color.get(), path)) // which said why
        {
            std::fprintf(stderr, "%s: could not write %s\n", program, path.c_str());
            return 1;
        }
        if (images)
            images->push_back(frame.color);
        const osgTrilinear::RenderOptions& o = v.own ? *v.own : options;
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        std::printf("wrote %s (%dx%d, %.0f ms)%s%s\n", path.c_str(), o.width, o.height, ms,
                    v.note.empty() ? "" : ": ", v.note.c_str());
    }
    return 0;
}

/** The window of runViewer(). */
struct Window
{
    int width = 800, height = 600;
    double fovy = 30.0;
    double zNear = 1.0, zFar = 1000.0;
    osg::Vec4 background;
    View home; ///< the trackball's home position
};

/** Opens a viewer on scene in a window, with a trackball at the window's home, the stats and
 *  help handlers and the example's own keys (may be null); prints message and runs. */
inline int runViewer(osg::Node* scene, const Window& window, osgGA::GUIEventHandler* keys,
                     const char* message)
{
    osgViewer::Viewer viewer;
    viewer.setUpViewInWindow(50, 50, window.width, window.height);
    viewer.getCamera()->setClearColor(window.background);
    viewer.getCamera()->setProjectionMatrixAsPerspective(
        window.fovy, double(window.width) / window.height, window.zNear, window.zFar);
    osg::ref_ptr<osgGA::TrackballManipulator> manipulator = new osgGA::TrackballManipulator;
    manipulator->setHomePosition(window.home.eye, window.home.centre, window.home.up);
    viewer.setCameraManipulator(manipulator.get());
    viewer.addEventHandler(new osgViewer::StatsHandler);
    viewer.addEventHandler(new osgViewer::HelpHandler);
    if (keys)
        viewer.addEventHandler(keys);
    viewer.setSceneData(scene);
    std::printf("%s\n", message);
    return viewer.run();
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
