// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The properties of an attachment's driver (internal), for the two wrappers that write them: the
// UpdateAttachment callback's and the Attachment node's (which forwards them to its own driver,
// with the same names and files as before the driver). In order: the host geometry (an object of
// the same file: osgDB writes it once and refers to it by its unique ID), the anchor array, the
// thickness, offset and width, the host-transform flag. T is UpdateAttachment or Attachment
// (the same accessors); messages name T's class ("Attachment::Thickness: ...").
#pragma once

#include "AnchorValues.h"
#include "SerializerUtil.h"

#include <osg/Geometry>
#include <osgDB/ObjectWrapper>
#include <osgDB/Serializer>

#include <string>
#include <vector>

namespace osgTrilinear
{
namespace serializers
{
namespace attachment
{

template <class T> std::string where(const T& driver, const char* property)
{
    return std::string(driver.className()) + "::" + property;
}

template <class T> bool checkHost(const T& driver)
{
    return driver.getHost() != nullptr;
}

template <class T> bool readHost(osgDB::InputStream& is, T& driver)
{
    if (failedBefore(is))
        return false;
    osg::ref_ptr<osg::Object> object = is.readObject();
    if (failedBefore(is))
        return false;
    osg::Geometry* host = dynamic_cast<osg::Geometry*>(object.get());
    if (object && !host)
        return fail(is, where(driver, "Host"), "the host is not an osg::Geometry");
    driver.setHost(host);
    return true;
}

template <class T> bool writeHost(osgDB::OutputStream& os, const T& driver)
{
    os.writeObject(driver.getHost());
    return true;
}

template <class T> bool checkAnchors(const T& driver)
{
    return !driver.getAnchors().empty();
}

template <class T> bool readAnchors(osgDB::InputStream& is, T& driver)
{
    unsigned int columns = 0, rows = 0;
    std::vector<osg::ref_ptr<Anchor>> anchors;
    if (!readAnchorArray(is, where(driver, "Anchors"), columns, rows, anchors))
        return false;
    driver.setAnchors(columns, rows, anchors);
    return true;
}

template <class T> bool writeAnchors(osgDB::OutputStream& os, const T& driver)
{
    writeAnchorArray(os, driver.getNumColumns(), driver.getNumRows(), driver.getAnchors());
    return true;
}

template <class T> bool checkThickness(const T& driver)
{
    return driver.getThickness() != 1.0;
}

template <class T> bool readThickness(osgDB::InputStream& is, T& driver)
{
    double d = 0.0;
    if (!readFiniteDouble(is, where(driver, "Thickness"), d))
        return false;
    if (d == 0.0)
        return fail(is, where(driver, "Thickness"), "zero thickness");
    driver.setThickness(d);
    return true;
}

template <class T> bool writeThickness(osgDB::OutputStream& os, const T& driver)
{
    writeDouble(os, driver.getThickness());
    os << std::endl;
    return true;
}

template <class T> bool checkOffset(const T& driver)
{
    return driver.getOffset() != 0.0;
}

template <class T> bool readOffset(osgDB::InputStream& is, T& driver)
{
    double d = 0.0;
    if (!readFiniteDouble(is, where(driver, "Offset"), d))
        return false;
    driver.setOffset(d);
    return true;
}

template <class T> bool writeOffset(osgDB::OutputStream& os, const T& driver)
{
    writeDouble(os, driver.getOffset());
    os << std::endl;
    return true;
}

template <class T> bool checkWidth(const T& driver)
{
    return driver.getWidth() != 1.0;
}

template <class T> bool readWidth(osgDB::InputStream& is, T& driver)
{
    double d = 0.0;
    if (!readFiniteDouble(is, where(driver, "Width"), d))
        return false;
    if (!(d > 0.0))
        return fail(is, where(driver, "Width"), "the width must be positive");
    driver.setWidth(d);
    return true;
}

template <class T> bool writeWidth(osgDB::OutputStream& os, const T& driver)
{
    writeDouble(os, driver.getWidth());
    os << std::endl;
    return true;
}

/** Registers the properties on T's wrapper (version 0 of the osgTrilinear domain). */
template <class T> void addProperties(osgDB::ObjectWrapper* wrapper)
{
    using User = osgDB::UserSerializer<T>;
    const osgDB::BaseSerializer::Type rw = osgDB::BaseSerializer::RW_USER;
    wrapper->addSerializer(new User("Host", &checkHost<T>, &readHost<T>, &writeHost<T>), rw);
    wrapper->addSerializer(new User("Anchors", &checkAnchors<T>, &readAnchors<T>, &writeAnchors<T>),
                           rw);
    wrapper->addSerializer(
        new User("Thickness", &checkThickness<T>, &readThickness<T>, &writeThickness<T>), rw);
    wrapper->addSerializer(new User("Offset", &checkOffset<T>, &readOffset<T>, &writeOffset<T>),
                           rw);
    wrapper->addSerializer(new User("Width", &checkWidth<T>, &readWidth<T>, &writeWidth<T>), rw);
    wrapper->addSerializer(new osgDB::PropByValSerializer<T, bool>("FollowHostTransforms", true,
                                                                   &T::getFollowHostTransforms,
                                                                   &T::setFollowHostTransforms),
                           osgDB::BaseSerializer::RW_BOOL);
}

} // namespace attachment
} // namespace serializers
} // namespace osgTrilinear
