// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// osgtrilinear_edit: opens a model (or a file with deformations), shows the cages of its lattices,
// edits them with the mouse (osgTrilinear::LatticeEditor), saves, bakes, renders headless.
#include "EditBatch.h"
#include "EditScene.h"
#include "EditView.h"

#include <osgTrilinear/headless/Headless>
#include <osgTrilinear/lattice/LatticeEditor>
#include <osgTrilinear/lattice/UpdateLattice>

#include <osg/ArgumentParser>
#include <osgGA/TrackballManipulator>
#include <osgViewer/ViewerEventHandlers>

#include <iostream>

namespace
{

const char* const Kinds[] = {"twist", "bend", "taper", "cylinder", "torus"};

void usage(osg::ArgumentParser& args)
{
    osg::ApplicationUsage* u = args.getApplicationUsage();
    u->setApplicationName(args.getApplicationName());
    u->setCommandLineUsage(args.getApplicationName() + " [options] model");
    u->addCommandLineOption("--grid <nx> <ny> <nz>",
                            "put a new lattice of nx*ny*nz cells around the model");
    u->addCommandLineOption("--twist <angle>[,axis]",
                            "put a twist around the model, angles in degrees (also --bend, "
                            "--taper, --cylinder, --torus: the .deform kinds)");
    u->addCommandLineOption("--out <file>", "save here ('s' in the viewer; at once with --batch)");
    u->addCommandLineOption("--bake <file>",
                            "write the deformed scene as plain geometry, then exit");
    u->addCommandLineOption("--headless <png>", "render one image off-screen, then exit");
    u->addCommandLineOption("--size <w> <h>", "the headless image's size (default 640 480)");
    u->addCommandLineOption("--view <side>", std::string("the headless image's view: ") +
                                                 edit::viewNames() + " (default home)");
    u->addCommandLineOption("--cage on|off|only",
                            "the headless image: model and cages (default), model, cages");
    u->addCommandLineOption("--move <i,j,k,dx,dy,dz>", "move control point (i,j,k) by (dx,dy,dz)");
    u->addCommandLineOption("--set <i,j,k,x,y,z>", "put control point (i,j,k) at (x,y,z)");
    u->addCommandLineOption("--pose <name,time>",
                            "record the points as a pose keyed at time seconds (UpdateLattice)");
    u->addCommandLineOption("--edits <file>",
                            "lines 'move i,j,k,dx,dy,dz', 'set i,j,k,x,y,z', 'pose name,time'");
    u->addCommandLineOption("--lattice <n>", "the lattice the edits apply to (default 0)");
    u->addCommandLineOption("--falloff <radius>", "proportional editing radius (world units)");
    u->addCommandLineOption("--batch", "no viewer: do --out, --bake, --headless and exit");
    u->addKeyboardMouseBinding("Left drag on a point", "move it (x/y/z held: along that axis)");
    u->addKeyboardMouseBinding("Ctrl+click", "add a point to the selection");
    u->addKeyboardMouseBinding("u / U", "undo / redo");
    u->addKeyboardMouseBinding("r", "snap the selection (or all) back to rest");
    u->addKeyboardMouseBinding("[ / ]", "smaller / larger falloff radius");
    u->addKeyboardMouseBinding("n", "edit the next lattice");
    u->addKeyboardMouseBinding("c", "show / hide the cages");
    u->addKeyboardMouseBinding("s", "save to --out (default <model>.edited.osgt)");
    u->addKeyboardMouseBinding("k", "record the lattice as a pose (osgTrilinear::UpdateLattice)");
    u->addKeyboardMouseBinding("i", "OSG's frame statistics");
}

// The viewer's own keys: next lattice, cages on/off, save.
class EditKeys : public osgGA::GUIEventHandler
{
public:
    EditKeys(osg::Node* scene, osg::Group* cages,
             const std::vector<osg::ref_ptr<osgTrilinear::LatticeEditor>>& editors,
             const std::string& out)
        : _scene(scene), _cages(cages), _editors(editors), _out(out)
    {
        activate(0);
    }

    bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override
    {
        if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN || ea.getHandled())
            return false;
        std::string error;
        switch (ea.getKey())
        {
        case 'n':
            activate((_active + 1) % std::max<std::size_t>(1, _editors.size()));
            return true;
        case 'c':
            _cages->setNodeMask(_cages->getNodeMask() ? 0u : ~0u);
            return true;
        case 'k':
            recordPose();
            return true;
        case 's':
            if (edit::saveScene(*_scene, _out, error))
                std::cout << "saved " << _out << std::endl;
            else
                std::cerr << "osgtrilinear_edit: " << error << std::endl;
            return true;
        default:
            return false;
        }
    }

private:
    // The lattice being edited, as a pose of its UpdateLattice (made on first use).
    void recordPose()
    {
        if (_active >= _editors.size())
            return;
        osgTrilinear::DeformationNode* node = _editors[_active]->getCage()->getDeformation();
        std::string error;
        osgTrilinear::UpdateLattice* cb = edit::poseCallback(*node, error);
        if (!cb)
        {
            std::cerr << "osgtrilinear_edit: " << error << std::endl;
            return;
        }
        const std::string name = "pose" + std::to_string(cb->getPoses().size());
        cb->recordPose(name, *node);
        std::cout << "recorded " << name << " of '" << cb->getName() << "'" << std::endl;
    }

    void activate(std::size_t n)
    {
        _active = n;
        for (std::size_t e = 0; e < _editors.size(); ++e)
        {
            _editors[e]->setEnabled(e == n);
            _editors[e]->getCage()->setPointSize(e == n ? 8.0f : 4.0f);
        }
        if (n < _editors.size())
            std::cout << "editing lattice " << n << std::endl;
    }

    osg::ref_ptr<osg::Node> _scene;
    osg::ref_ptr<osg::Group> _cages;
    std::vector<osg::ref_ptr<osgTrilinear::LatticeEditor>> _editors;
    std::string _out;
    std::size_t _active = 0;
};

// --out, --bake and --headless without a viewer; the exit status.
int runBatch(const osg::Node& scene, osg::Node* root, const std::string& out,
             const std::string& bake, const std::string& headless, int width, int height,
             const std::string& view, const osg::BoundingSphere& framing)
{
    int rc = 0;
    std::string error;
    const auto fail = [&rc](const std::string& message)
    {
        std::cerr << "osgtrilinear_edit: " << message << std::endl;
        rc = 1;
    };
    if (!out.empty() && !edit::saveScene(scene, out, error))
        fail(error);
    if (!bake.empty() && !edit::bakeScene(scene, bake, error))
        fail(error);
    osgTrilinear::RenderOptions options; // the camera of a viewer: fovy 30, the trackball's home
    options.width = width;
    options.height = height;
    options.projectionMatrix =
        osg::Matrixd::perspective(options.fovy, double(width) / height, 1.0, 10000.0);
    osg::Matrixd viewMatrix;
    if (!headless.empty() &&
        !edit::viewMatrix(view, framing, *options.projectionMatrix, viewMatrix))
        fail("--view " + view + ": expected " + edit::viewNames());
    options.viewMatrix = viewMatrix;
    if (headless.empty() || rc != 0)
        return rc;
    // Rendering and writing apart: writePNG has said why a write failed.
    osg::ref_ptr<osg::Image> image = osgTrilinear::renderToImage(root, options);
    if (!image.valid())
        fail("could not render '" + headless + "'");
    else if (!osgTrilinear::writePNG(image.get(), headless))
        fail("could not write '" + headless + "'");
    return rc;
}

// The viewer: one editor per lattice, the program's keys, OSG's statistics on 'i'.
int runViewer(osgViewer::Viewer& viewer, osg::Node* root, osg::Node* scene, osg::Group* cageGroup,
              const std::vector<osgTrilinear::LatticeCage*>& cages, double falloff,
              const std::string& out)
{
    std::vector<osg::ref_ptr<osgTrilinear::LatticeEditor>> editors;
    for (osgTrilinear::LatticeCage* cage : cages)
    {
        editors.push_back(new osgTrilinear::LatticeEditor(cage));
        editors.back()->setFalloffRadius(falloff);
    }
    for (const auto& e : editors)
        viewer.addEventHandler(e.get());
    viewer.addEventHandler(new EditKeys(scene, cageGroup, editors, out));
    osg::ref_ptr<osgViewer::StatsHandler> stats = new osgViewer::StatsHandler;
    stats->setKeyEventTogglesOnScreenStats('i');
    viewer.addEventHandler(stats.get());
    viewer.setCameraManipulator(new osgGA::TrackballManipulator);
    viewer.setSceneData(root);
    return viewer.run();
}

} // namespace

int main(int argc, char** argv)
{
    std::vector<edit::Edit> edits; // in the order given, so taken before osg::ArgumentParser
    std::string editError;
    const bool editsRead = edit::takeEdits(argc, argv, edits, editError);
    osg::ArgumentParser args(&argc, argv);
    usage(args);
    if (args.read("-h") || args.read("--help"))
    {
        args.getApplicationUsage()->write(std::cout);
        return 0;
    }

    osg::Vec3i res(0, 0, 0);
    const bool grid = args.read("--grid", res.x(), res.y(), res.z());
    std::string kind, value;
    for (const char* k : Kinds)
        if (args.read(std::string("--") + k, value))
            kind = std::string(k) + "(" + value + ")";
    std::string out, bake, headless;
    args.read("--out", out);
    args.read("--bake", bake);
    args.read("--headless", headless);
    int width = 640, height = 480;
    args.read("--size", width, height);
    double falloff = 0.0;
    args.read("--falloff", falloff);
    std::string view = "home", cage = "on";
    args.read("--view", view);
    args.read("--cage", cage);
    edit::CageMode cageMode = edit::CageMode::ON;
    int lattice = 0;
    args.read("--lattice", lattice);
    const bool batch = args.read("--batch") || !bake.empty() || !headless.empty();
    args.reportRemainingOptionsAsUnrecognized();
    if (grid && (res.x() < 1 || res.y() < 1 || res.z() < 1))
        args.reportError("--grid needs at least one cell per axis");
    if (width <= 0 || height <= 0)
        args.reportError("--size needs a positive width and height");
    if (!editsRead)
        args.reportError(editError);
    if (!edit::parseCageMode(cage, cageMode))
        args.reportError("--cage " + cage + ": expected on, off or only");
    osg::Matrixd unusedView;
    if (!edit::viewMatrix(view, osg::BoundingSphere(), osg::Matrixd(), unusedView))
        args.reportError("--view " + view + ": expected " + edit::viewNames());
    if (lattice < 0)
        args.reportError("--lattice needs an index from 0");
    // One line that names the mistake; the usage only on --help.
    std::string mistake;
    if (args.errors())
        mistake = args.getErrorMessageMap().begin()->first;
    else if (argc < 2)
        mistake = "no model given";
    else if (argc > 2)
        mistake = "one model expected, not " + std::to_string(argc - 1) + " ('" + argv[1] + "', '" +
                  argv[2] + "'...)";
    if (!mistake.empty())
    {
        std::cerr << "osgtrilinear_edit: " << mistake << " (--help lists the options)" << std::endl;
        return 1;
    }
    const std::string input = argv[1];
    if (out.empty() && !batch)
        out = input + ".edited.osgt";

    std::string error;
    osg::ref_ptr<osg::Node> scene = edit::loadModel(input, error);
    if (scene && (grid || !kind.empty()))
        scene = edit::wrapModel(scene.get(), kind, res, error);
    if (!scene)
    {
        std::cerr << "osgtrilinear_edit: " << error << std::endl;
        return 1;
    }
    const std::vector<osgTrilinear::DeformationNode*> nodes = edit::findDeformations(scene.get());
    if (!edits.empty())
    {
        if (std::size_t(lattice) >= nodes.size())
            error = "--lattice " + std::to_string(lattice) + ": the scene has " +
                    std::to_string(nodes.size()) + " deformation node(s)";
        else
            scene = edit::applyEdits(scene.get(), *nodes[lattice], edits, error);
        if (!error.empty())
        {
            std::cerr << "osgtrilinear_edit: " << error << std::endl;
            return 1;
        }
    }
    std::cout << edit::describe(nodes);

    std::vector<osgTrilinear::LatticeCage*> cages;
    osg::ref_ptr<osg::Group> cageGroup = edit::makeCages(nodes, cages);
    osg::ref_ptr<osg::Group> root = new osg::Group;
    root->addChild(scene.get());
    root->addChild(cageGroup.get());
    if (batch)
    {
        // Every cage mode frames model and cages alike, so its pictures share the camera.
        const osg::BoundingSphere framing = root->getBound();
        root->removeChildren(0, root->getNumChildren());
        osg::ref_ptr<osg::Group> picture =
            edit::pictureScene(scene.get(), cageGroup.get(), cages, cageMode);
        return runBatch(*scene, picture.get(), out, bake, headless, width, height, view, framing);
    }

    osgViewer::Viewer viewer(args);
    return runViewer(viewer, root.get(), scene.get(), cageGroup.get(), cages, falloff, out);
}
