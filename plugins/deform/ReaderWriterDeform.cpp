// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The .deform pseudo-loader: "model.osgt.twist(180).deform" loads model.osgt and wraps it in an
// osgTrilinear::DeformationGrid fitted to the model's bounding box. The kinds, their arguments
// and axes are listed in DeformSpec.cpp (kinds()) and plugins/README.md. "model.osgt.bake.deform"
// (or any kind with the option DeformBake) reads the scene baked into plain geometry
// (osgTrilinear::bakeDeformations), e.g. for osgconv.

#include <osgTrilinear/math/DeformSpec>

#include <osgTrilinear/Bake>
#include <osgTrilinear/DeformationGrid>

#include <osg/Notify>
#include <osgDB/FileNameUtils>
#include <osgDB/ReadFile>
#include <osgDB/Registry>

#include <sstream>

namespace
{

namespace math = osgTrilinear::math;
namespace deform = osgTrilinear::math::deform;

class ReaderWriterDeform : public osgDB::ReaderWriter
{
public:
    ReaderWriterDeform()
    {
        supportsExtension("deform",
                          "osgTrilinear deformation pseudo-loader: "
                          "<model file>.<kind>(<arguments>).deform, angles in degrees, "
                          "axis x, y or z (the kinds are listed with the options), e.g. "
                          "'cow.osgt.twist(90).deform'; '<model file>.bake.deform' bakes");
        // Listed as options so that osgconv --format deform shows the whole usage.
        for (const deform::KindHelp& kind : deform::kinds())
            supportsOption(kind.signature, kind.description);
        supportsOption("DeformResolution=<n>|<nx,ny,nz>",
                       "cells of the grid (default: per kind, fine along the bent axes)");
        supportsOption("DeformMode=PRECISE|HARDWARE", "evaluation mode of the grid");
        supportsOption("DeformBake", "return the deformed scene baked into plain geometry");
        supportsOption("DeformSmooth[=CUBIC_BSPLINE|CATMULL_ROM|TRILINEAR]",
                       "a cubic grid (default of the bare option: the B-spline fit)");
        supportsOption("DeformBorder=LINEAR|CLAMPED|ZERO",
                       "ghost points of a cubic grid: linear extrapolation (default), the border "
                       "points' displacements (Blender's lattices), none");
        supportsOption("DeformStrength=<s>",
                       "how much of the deformation applies, in [0, 1] (default 1)");
    }

    const char* className() const override { return "osgTrilinear deformation pseudo-loader"; }

    // osgconv reads objects.
    ReadResult readObject(const std::string& fileName, const Options* options) const override
    {
        return readNode(fileName, options);
    }

    ReadResult readNode(const std::string& fileName, const Options* options) const override
    {
        if (!acceptsExtension(osgDB::getLowerCaseFileExtension(fileName)))
            return ReadResult::FILE_NOT_HANDLED;

        bool bake = false;
        std::string baked;
        if (isBakeName(fileName, baked))
        {
            std::string why;
            osg::ref_ptr<osg::Node> model = readModel(baked, options, why);
            if (!model)
                return failure(fileName, why);
            return osgTrilinear::bakeDeformations(*model).release();
        }

        deform::Spec spec;
        math::Status s = deform::parse(fileName, spec);
        if (!s)
            return failure(fileName, s.message());

        math::IVec3 res = deform::defaultResolution(spec);
        std::string mode;
        math::Interpolation kind = math::Interpolation::Trilinear;
        math::BorderRule rule = math::BorderRule::Linear;
        double strength = 1.0;
        if (options)
        {
            std::istringstream tokens(options->getOptionString());
            std::string token;
            while (tokens >> token)
            {
                if (token.compare(0, 17, "DeformResolution=") == 0)
                {
                    s = deform::parseResolution(token.substr(17), res);
                    if (!s)
                        return failure(fileName, s.message());
                }
                else if (token == "DeformBake")
                    bake = true;
                else if (token == "DeformSmooth" || token.compare(0, 13, "DeformSmooth=") == 0)
                {
                    s = deform::parseSmooth(token.size() > 13 ? token.substr(13) : "", kind);
                    if (!s)
                        return failure(fileName, s.message());
                }
                else if (token.compare(0, 13, "DeformBorder=") == 0)
                {
                    s = deform::parseBorderRule(token.substr(13), rule);
                    if (!s)
                        return failure(fileName, s.message());
                }
                else if (token.compare(0, 15, "DeformStrength=") == 0)
                {
                    s = deform::parseStrength(token.substr(15), strength);
                    if (!s)
                        return failure(fileName, s.message());
                }
                else if (token.compare(0, 11, "DeformMode=") == 0)
                {
                    mode = token.substr(11);
                    if (mode != "PRECISE" && mode != "HARDWARE")
                        return failure(fileName,
                                       "DeformMode '" + mode + "' is not PRECISE or HARDWARE");
                }
                else if (isOwnOption(token))
                    return failure(fileName, "unknown option '" + token + "'; the options are " +
                                                 ownOptions());
                // Any other token is for the model's reader, which gets the same options.
            }
        }

        std::string why;
        osg::ref_ptr<osg::Node> model = readModel(spec.modelFile, options, why);
        if (!model)
            return failure(fileName, why);

        const osg::BoundingBoxd b = osgTrilinear::computeDomain(*model);
        if (!b.valid())
            return failure(fileName, "the model '" + spec.modelFile + "' has no geometry");
        const math::Box box(math::Vec3(b.xMin(), b.yMin(), b.zMin()),
                            math::Vec3(b.xMax(), b.yMax(), b.zMax()));

        math::Grid grid;
        s = deform::makeGrid(spec, box, res, grid, kind, rule);
        if (!s)
            return failure(fileName, s.message());

        osg::ref_ptr<osgTrilinear::DeformationGrid> node = new osgTrilinear::DeformationGrid;
        node->setGrid(grid);
        node->setStrength(strength); // in [0, 1]: checked above
        if (mode == "HARDWARE")
            node->setEvaluationMode(osgTrilinear::DeformationNode::HARDWARE);
        node->setName(osgDB::getSimpleFileName(fileName));
        node->addChild(model.get());
        if (bake)
            return osgTrilinear::bakeDeformations(*node).release();
        return node.release();
    }

private:
    // The pseudo-loader's options all begin with "Deform" (in any case, so that a misspelt
    // "deformResolution" is ours too); the model's reader gets the others.
    static bool isOwnOption(const std::string& token)
    {
        return osgDB::convertToLowerCase(token.substr(0, 6)) == "deform";
    }

    // The options as supportsOption() lists them (the kinds are not options of the string).
    std::string ownOptions() const
    {
        std::string list;
        for (const auto& option : supportedOptions())
            if (isOwnOption(option.first))
                list += (list.empty() ? "" : ", ") + option.first;
        return list;
    }

    // "<model>.bake.deform": the model's file name in model.
    static bool isBakeName(const std::string& fileName, std::string& model)
    {
        const std::string suffix = ".bake.deform";
        if (fileName.size() <= suffix.size() ||
            osgDB::convertToLowerCase(fileName.substr(fileName.size() - suffix.size())) != suffix)
            return false;
        model = fileName.substr(0, fileName.size() - suffix.size());
        return true;
    }

    // The model through the Registry, which does not print: its reason goes into the one line
    // the caller prints.
    static osg::ref_ptr<osg::Node> readModel(const std::string& file, const Options* options,
                                             std::string& why)
    {
        ReadResult result = osgDB::Registry::instance()->readNode(file, options);
        if (result.validNode())
            return result.getNode();
        why = "could not load the model '" + file + "'";
        if (!result.message().empty())
            why += " (" + result.message() + ")";
        else if (result.status() == ReadResult::FILE_NOT_FOUND)
            why += " (file not found)";
        else if (result.status() == ReadResult::FILE_NOT_HANDLED)
            why += " (no plugin reads it)";
        return nullptr;
    }

    // osgDB::readNodeFile() prints the message of a failed read, once: warning here as well
    // would print it twice.
    static ReadResult failure(const std::string& fileName, const std::string& message)
    {
        return ReadResult("osgdb_deform: cannot read '" + fileName + "': " + message);
    }
};

} // namespace

REGISTER_OSGPLUGIN(deform, ReaderWriterDeform)
