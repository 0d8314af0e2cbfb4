#pragma once
// GLSL 3.30 sources of the renderer's passes.
#include <string>

namespace buoy::shaders {

// A triangle that covers the screen, drawn with no vertex buffer; v_uv in [0, 1].
extern const char* const kFullscreenVertex;
// Particles as sphere impostors: point sprites sized from the radius and the distance.
extern const char* const kSphereSpriteVertex;

// Screen-space fluid surface (van der Laan et al. 2009; Truong & Yuksel 2018).
std::string sphere_depth_fragment();
std::string thickness_fragment();
extern const char* const kBilateralDepthFilterFragment;
std::string surface_composite_fragment();

// Particle splatting (Adams, Lenaerts & Dutre 2006): visibility, attributes, resolve.
std::string splat_visibility_fragment();
std::string splat_attribute_fragment();
extern const char* const kSplatResolveFragment;

// The scene around the fluid: sky, floor, container, obstacles and bodies.
extern const char* const kSceneVertex;
extern const char* const kSceneFragment;
std::string sky_fragment();
extern const char* const kCopyFragment;

}  // namespace buoy::shaders
