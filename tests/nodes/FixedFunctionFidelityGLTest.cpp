// SPDX-License-Identifier: MIT
// Fixed-function fidelity (docs/DESIGN.md section 6, issue 4 point 2): under a deformation that is
// the identity on the drawn content but not linear (so it takes the vertex-shader path with the
// default program), a scene renders like the same scene without the deformation.
//
// Each case renders three images on llvmpipe: the plain scene with the feature (reference), the
// same scene with an identity DeformationGrid inserted above the content (must match the
// reference within the case's per-pixel tolerance), and the plain scene without the feature
// (must differ from the reference in many pixels by more than that tolerance, so the case fails
// when the emulation ignores the feature). Measured differences are printed and recorded as
// test properties ("max", "over", "mean", "featureOver").
//
// Covered: osg::Material ambient, diffuse, specular, emission, shininess with FRONT and BACK
// different (back faces through two-sided lighting); the headlight; osg::LightSource nodes above
// the deformation (positional with attenuation, directional, spot with cutoff and exponent,
// several at once, GL_LIGHTi enabled above or only below the deformation); osg::LightModel
// ambient, local viewer and two-sided (set above the deformation); ColorMaterial with vertex
// colours (AMBIENT_AND_DIFFUSE, DIFFUSE, AMBIENT, EMISSION, SPECULAR; set above or below the
// deformation, and OFF below overriding a mode above); GL_LIGHTING off above or only below;
// texture unit 0 (a checker osg::Texture2D, MODULATE) with an osg::TexMat above or below; osg::Fog
// LINEAR, EXP and EXP2 (fragment depth); diffuse alpha with blending; rotations, translations and
// a uniform scale (GL_NORMALIZE on) above and below the deformation.
//
// Tolerance: no channel may differ by more than 2 (of 255) outside 0.2% of the pixels (the
// silhouette, where float rounding through the grid may move an edge). Measured on llvmpipe
// (Mesa 22.3): every case differs by at most 1 in any channel, with no pixel past 2.
//
// Also (FixedFunctionFidelityMoreGLTest): a two-sided LightModel set only below the deformation,
// a one-sided one below a two-sided one above, LightModel SEPARATE_SPECULAR_COLOR, and modes or
// materials changed below the deformation after the first frames, with and without
// DeformationNode::dirtySubgraphState() (the nodekit takes a signature of the state below at
// every cull and mirrors it again when it changes).
//
// The rest of the fixed-function vertex stage (texture units 0-7, TexGen, GL_NORMALIZE and
// GL_RESCALE_NORMAL, scaled matrices, secondary colours, fog coordinates, points, clip planes,
// lights below the deformation) is in DropInCorpusGLTest, on the identity oracle of issue 10.
//
// Not covered: per-pixel lighting (the emulation is per vertex, like the fixed pipeline, and
// per-pixel programs are the application's own, see UserShaderGLTest); flat shading; the HARDWARE
// evaluation mode; real GPUs (every number here is llvmpipe's); deformations that are not the
// identity (shading then follows the deformed normals by design, see NormalMethodGLTest).
//
// The harness is FixedFunctionScene.h, the case table FixedFunctionFidelityCases.cpp.
#include "FixedFunctionScene.h"

using namespace fixedfunction;

namespace
{

class FixedFunctionFidelityGLTest : public ::testing::TestWithParam<FeatureCase>
{
};

TEST_P(FixedFunctionFidelityGLTest, DeformedByIdentityMatchesUndeformed)
{
    checkCase(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Features, FixedFunctionFidelityGLTest,
                         ::testing::ValuesIn(fidelityCases()),
                         [](const ::testing::TestParamInfo<FeatureCase>& info)
                         { return info.param.name; });

} // namespace
