// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The values of an Anchor as plain numbers (internal): the readers and writers that the Anchor
// wrapper's properties and the attachments' inline anchor array share (Anchor.cpp), and that
// array itself (AnchorArray.cpp).
#pragma once

#include <osgTrilinear/attachment/Anchor>

#include <osgDB/InputStream>
#include <osgDB/OutputStream>

#include <string>
#include <vector>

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

/** An attachment's anchor array, inline or (files written before) nested Anchor objects: the
 *  counts checked against math::Grid's caps before anything is allocated. */
bool readAnchorArray(osgDB::InputStream& is, const std::string& where, unsigned int& columns,
                     unsigned int& rows, std::vector<osg::ref_ptr<Anchor>>& anchors);
/** The inline form. */
void writeAnchorArray(osgDB::OutputStream& os, unsigned int columns, unsigned int rows,
                      const std::vector<osg::ref_ptr<Anchor>>& anchors);

/** A double that is finite and within +-math::MaxCoordinate; false with the read failed else. */
bool readFiniteDouble(osgDB::InputStream& is, const std::string& where, double& d);

} // namespace serializers
} // namespace osgTrilinear
