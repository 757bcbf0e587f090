// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
#pragma once

// Reading deformed vertices back from the GPU: a program draws vertex i as a point into pixel
// (i % side, i / side) of a float image, its colour the deformed eye position (or normal) that
// the nodekit's GLSL functions give; a pre-render camera with identity view and projection (eye
// space = the scene's world space) renders into that image.

#include <osgTrilinear/Shaders>

#include <osg/Camera>
#include <osg/Image>
#include <osg/Program>

#include <string>

namespace testsupport
{

enum class ReadbackValue
{
    Position, ///< osgTrilinear_deformVertex()
    Normal    ///< osgTrilinear_deformNormal() of gl_Normal
};

/** The read-back program for a side x side image (the nodekit's shaders of that mode added). */
inline osg::ref_ptr<osg::Program>
makeReadbackProgram(osgTrilinear::DeformationNode::EvaluationMode mode, ReadbackValue value,
                    int side = 32)
{
    const std::string s = std::to_string(side);
    const std::string vertex =
        std::string("#version 130\n"
                    "vec4 osgTrilinear_deformVertex(vec4 vertex, out mat3 jacobian);\n"
                    "vec3 osgTrilinear_deformNormal(vec3 normal, mat3 jacobian);\n"
                    "out vec4 value;\n"
                    "void main()\n"
                    "{\n"
                    "    mat3 jacobian;\n"
                    "    vec4 position = osgTrilinear_deformVertex(gl_Vertex, jacobian);\n") +
        (value == ReadbackValue::Position
             ? "    value = position;\n"
             : "    value = vec4(osgTrilinear_deformNormal(gl_Normal, jacobian), 1.0);\n") +
        "    int i = gl_VertexID;\n"
        "    vec2 pixel = vec2(float(i % " +
        s + ") + 0.5, float(i / " + s + ") + 0.5) / " + s +
        ".0;\n"
        "    gl_Position = vec4(pixel * 2.0 - 1.0, 0.0, 1.0);\n"
        "}\n";
    osg::ref_ptr<osg::Program> program = new osg::Program;
    osgTrilinear::addDeformationShaders(program.get(), mode);
    program->addShader(new osg::Shader(osg::Shader::VERTEX, vertex));
    program->addShader(new osg::Shader(osg::Shader::FRAGMENT,
                                       "#version 130\n"
                                       "in vec4 value;\n"
                                       "void main() { gl_FragColor = value; }\n"));
    return program;
}

/** A pre-render camera drawing its children into image (made here: side x side, RGBA32F). */
inline osg::ref_ptr<osg::Camera> makeReadbackCamera(osg::ref_ptr<osg::Image>& image, int side = 32)
{
    image = new osg::Image;
    image->allocateImage(side, side, 1, GL_RGBA, GL_FLOAT);
    image->setInternalTextureFormat(GL_RGBA32F_ARB);
    osg::ref_ptr<osg::Camera> camera = new osg::Camera;
    camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    camera->setViewMatrix(osg::Matrixd::identity());
    camera->setProjectionMatrix(osg::Matrixd::identity());
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setCullingActive(false);
    camera->setRenderOrder(osg::Camera::PRE_RENDER);
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->setViewport(0, 0, side, side);
    camera->setClearColor(osg::Vec4(0, 0, 0, 0));
    camera->attach(osg::Camera::COLOR_BUFFER, image.get());
    return camera;
}

/** Pixel i of a read-back image as a vector. */
inline osg::Vec3d readbackAt(const osg::Image& image, int i)
{
    const float* data = reinterpret_cast<const float*>(image.data());
    return osg::Vec3d(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
}

} // namespace testsupport
