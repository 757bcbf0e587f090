// SPDX-License-Identifier: MIT
/* osgTrilinear - trilinear deformations for OpenSceneGraph. */
// The helper of the test "AttachExampleFrames":
//   osgTrilinearAttachFrameTool write <file.osgt>
// writes an animated osgAnimation model: the example's skinned figure (FigureScene.h) without
// its chain, its bones keyed by a BasicAnimationManager (one float channel per bone, on the
// bone's "rotate" element), placed far from the origin and scaled, so that a camera that does
// not frame the model it was given sees little or nothing of it;
//   osgTrilinearAttachFrameTool coverage <file.png>
// prints the percentage of the picture's pixels that differ from its corner pixel (the clear
// colour), i.e. how much of the frame the scene fills.
#include "FigureScene.h"

#include <osg/Image>
#include <osg/MatrixTransform>
#include <osgAnimation/Animation>
#include <osgAnimation/BasicAnimationManager>
#include <osgAnimation/Channel>
#include <osgDB/ReadFile>
#include <osgDB/WriteFile>

#include <cmath>
#include <cstdio>
#include <string>

namespace
{

int coverage(const char* file)
{
    osg::ref_ptr<osg::Image> image = osgDB::readRefImageFile(file);
    if (!image || image->getPixelFormat() != GL_RGBA || image->getDataType() != GL_UNSIGNED_BYTE)
    {
        std::fprintf(stderr, "cannot read %s as an RGBA8 picture\n", file);
        return 1;
    }
    const unsigned char* corner = image->data(0, 0);
    unsigned long covered = 0;
    for (int y = 0; y < image->t(); ++y)
        for (int x = 0; x < image->s(); ++x)
        {
            const unsigned char* p = image->data(x, y);
            covered += (p[0] != corner[0] || p[1] != corner[1] || p[2] != corner[2]) ? 1 : 0;
        }
    std::printf("%.1f\n", 100.0 * double(covered) / (double(image->s()) * image->t()));
    return 0;
}

int write(const char* file)
{
    const figure::Options o;
    figure::Figure f;
    figure::makeSkeleton(f, o);
    figure::makeRig(f, o);
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(f.rig.get());
    f.skeleton->addChild(geode.get());

    osg::ref_ptr<osgAnimation::Animation> animation = new osgAnimation::Animation;
    animation->setName("sway");
    animation->setPlayMode(osgAnimation::Animation::LOOP);
    for (int i = 0; i < o.bones; ++i)
    {
        osg::ref_ptr<osgAnimation::FloatLinearChannel> channel =
            new osgAnimation::FloatLinearChannel;
        channel->setName("rotate");
        channel->setTargetName("bone" + std::to_string(i));
        auto* keys = channel->getOrCreateSampler()->getOrCreateKeyframeContainer();
        for (int k = 0; k <= 16; ++k)
        {
            const double t = 0.25 * k;
            keys->push_back(osgAnimation::FloatKeyframe(
                t, float(0.35 * std::sin(1.3 * t + 0.6 * i) + (i ? 0.1 : 0.0))));
        }
        animation->addChannel(channel.get());
    }
    osg::ref_ptr<osgAnimation::BasicAnimationManager> manager =
        new osgAnimation::BasicAnimationManager;
    manager->registerAnimation(animation.get());

    osg::ref_ptr<osg::MatrixTransform> root = new osg::MatrixTransform(
        osg::Matrix::scale(3.0, 3.0, 3.0) * osg::Matrix::translate(60.0, 40.0, -25.0));
    root->addChild(f.skeleton.get());
    root->setUpdateCallback(manager.get());
    if (!osgDB::writeNodeFile(*root, file))
    {
        std::fprintf(stderr, "could not write %s\n", file);
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc == 3 && std::string(argv[1]) == "write")
        return write(argv[2]);
    if (argc == 3 && std::string(argv[1]) == "coverage")
        return coverage(argv[2]);
    std::fprintf(stderr, "usage: %s write <file.osgt> | coverage <file.png>\n", argv[0]);
    return 2;
}
