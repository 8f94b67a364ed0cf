// The texture maps of an MTL material (map_Kd, map_Ks, map_Ns, map_Ke, map_d, norm, bump or
// map_bump with -bm, map_Pr, map_Pm; -s, -o and -clamp), loaded into the scene's texture
// list once per file and use, and attached to the material made by toMaterial
// (scene/mtl_loader.h).
#pragma once
#include <string>
#include <vector>

#include <tiny_obj_loader.h>

#include "scene/mtl_loader.h"
#include "scene/scene.h"

namespace rt {

// A map whose file is missing is a warning ("MTL:LINE: map_Kd 'x.png' not found ...")
// and the material keeps its constant (a missing norm or bump: the normal is not
// perturbed); a file that is there but unreadable, damaged or too large is an
// InputError "MTL:LINE: map_Kd: FILE: problem". A map multiplies its constant (Kd, Ks,
// Ke, as the MTL spec says); a constant that is black (not given) is taken as 1. map_Ks
// and map_Ns (a factor on Ns) are read only where the material has a Phong lobe (illum
// 2, 8, 10). map_Pr and map_Pm (one channel, linear) multiply the roughness and metalness
// (a constant of 0 is taken as 1); map_Pr is read where a lobe is rough (metallic-
// roughness, glass, a mirror), map_Pm on a metallic-roughness material, each elsewhere
// a warning and ignored.
// norm and bump apply on every material; a -bm that is not finite is an InputError.
// map_d on an emitting material is dropped with a warning (light sampling would aim at
// its holes).
void attachTextures(const tinyobj::material_t& mtl, const std::vector<TextureStatement>& statements, Scene& scene,
                    Material& m, std::vector<std::string>& warnings);

}  // namespace rt
