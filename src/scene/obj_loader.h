// Wavefront OBJ meshes, with their MTL materials, appended to a Scene.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace rt {

struct ObjOptions {
    // Affine; applied to positions, with its inverse transpose to normals. A mirroring
    // transform has its triangles' winding flipped back, so front sides stay front.
    glm::mat4 transform{1.0f};
    // A scene material for every face instead of the MTL's (which is then not read).
    std::optional<uint32_t> material;
};

// Appends path's vertices, normals (vn, kept as shading normals; faces without them
// get kNoNormal), triangles and the materials they use to scene, so one scene can hold
// several meshes. Polygons are triangulated by ear clipping (triangulate.h); degenerate
// triangles go to scene.degenerateSkipped. Faces without a material, or naming one no
// library defines, get a grey diffuse default (kd 0.5).
// Throws InputError for unreadable, binary, empty or malformed files (obj_scan.h, with
// line numbers) and for faces too large to triangulate; scene may then hold part of
// the file. Warnings: missing MTL files, unknown material names, materials scaled for
// energy conservation or partly transparent, ignored statements and textures.
void loadObj(const std::string& path, Scene& scene, std::vector<std::string>& warnings,
             const ObjOptions& options = {});

}  // namespace rt
