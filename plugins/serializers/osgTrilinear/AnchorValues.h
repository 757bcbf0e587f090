/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The values of an Anchor as plain numbers (internal): the readers and writers that the Anchor
// wrapper's properties and the Attachment's inline anchor array share.
#pragma once

#include <osgTrilinear/Anchor>

#include <osgDB/InputStream>
#include <osgDB/OutputStream>

#include <string>

namespace osgTrilinear
{
namespace serializers
{

/** Reads a vertex index: binary, an unsigned int; text, a decimal number (a word that is not
 *  one fails the read instead of reading as 0). */
bool readIndex(osgDB::InputStream& is, const std::string& where, unsigned int& index);

/** Reads barycentric weights and checks them as the Anchor's setters do (finite, within
 *  +-1e30, a sum not zero relative to the largest weight); false with the read failed else. */
bool readBarycentric(osgDB::InputStream& is, const std::string& where, osg::Vec3d& b);

/** One anchor as nine numbers: the three vertex indices, the weights of the position, the
 *  weights of the tangent point. */
bool readAnchorValues(osgDB::InputStream& is, const std::string& where, Anchor& anchor);
void writeAnchorValues(osgDB::OutputStream& os, const Anchor& anchor);

} // namespace serializers
} // namespace osgTrilinear
