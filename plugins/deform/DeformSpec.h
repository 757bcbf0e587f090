/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The specification of the .deform pseudo-loader (internal): parsing and the grid it makes.
#pragma once

#include <osgTrilinear/math/Deformations>

#include <string>
#include <vector>

namespace osgTrilinear
{
namespace deform
{

/** One parsed "model.<kind>(<args>).deform" name. */
struct Spec
{
    std::string modelFile; ///< the file to load and wrap
    std::string kind;      ///< bend, twist, taper, cylinder or torus
    std::vector<double> numbers;
    math::Axis axis = math::Axis::Z;
    bool axisGiven = false;
};

/** A kind of deformation as the plugin lists it (osgconv --format deform). */
struct KindHelp
{
    const char* signature;   ///< e.g. "twist(angle[,axis])"
    const char* description; ///< what it does, angles in degrees
};

/** Every kind, in the order of the documentation. */
std::vector<KindHelp> kinds();

/** Parses the file name (with or without the trailing ".deform"); error messages say what
 *  was expected. */
math::Status parse(const std::string& fileName, Spec& spec);

/** Parses the resolution option "N" or "NX,NY,NZ". */
math::Status parseResolution(const std::string& text, math::IVec3& res);

/** The default resolution, per kind: fine along the axes the deformation bends, 1 elsewhere. */
math::IVec3 defaultResolution(const Spec& spec);

/** Samples the deformation of spec, fitted to box, into a grid of the given interpolation
 *  (a B-spline grid's control points fitted to pass through the deformation at the lattice). */
math::Status makeGrid(const Spec& spec, const math::Box& box, const math::IVec3& res,
                      math::Grid& grid, math::Interpolation kind = math::Interpolation::Trilinear);

/** Parses the smooth option's value: "" or CUBIC_BSPLINE (the B-spline fit), CATMULL_ROM,
 *  TRILINEAR. */
math::Status parseSmooth(const std::string& text, math::Interpolation& kind);

} // namespace deform
} // namespace osgTrilinear
