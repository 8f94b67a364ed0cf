// All lights of a scene, and the choice of one by power (lecture sec. 6, option 2).
// Area lights are the emitting primitives (one light per triangle or sphere);
// point, directional and background lights come from the scene description.
//
// A background is a constant one or an environment map (light/environment_light.h).
//
// Every sampling density here includes the light-selection probability, so the
// MIS weights see the density of the whole technique (Veach 1997, sec. 9.2).
#pragma once
#include <unordered_map>
#include <vector>

#include "core/distribution.h"
#include "core/math.h"
#include "light/environment_light.h"
#include "light/light_tree.h"
#include "scene/scene.h"

namespace rt {

struct LightSample {
    Vec3 wi;               // unit, from the shading point toward the light
    Vec3 target;           // point to aim the shadow ray at (already off the light's surface)
    bool finite = true;    // false: no target, the shadow ray runs to infinity
    Spectrum emitted{0.0f};// Le for area and background, I/d^2 for point, E for directional
    float pdf = 0.0f;      // solid-angle density (selection included); for a delta light, the selection probability
    bool delta = false;    // point and directional lights: no BSDF sample can find them
    uint32_t prim = 0xffffffffu;  // an area light's primitive (for its map_Ke), else none
};

// How next-event estimation chooses lights (lecture sec. 6): one light picked with
// probability proportional to its power (option 2), one picked uniformly, every light
// with a shadow ray each (option 1), or one picked by a light tree (light/light_tree.h)
// by power, distance and orientation as seen from the shading point. Auto (the default)
// is the tree from kLightTreeMinLights finite lights on, power below.
enum class LightSelection { Power, Uniform, All, Tree, Auto };

// The fewest finite (area and point) lights for which Auto builds a light tree
// (measured: bench/README.md, Light selection).
constexpr size_t kLightTreeMinLights = 8;

// "power", "uniform", "all", "tree" or "auto".
const char* lightSelectionName(LightSelection selection);

// How a point on a triangle emitter is chosen, as seen from the shading point:
//   Adaptive    uniformly in solid angle (Arvo 1995, light/spherical_triangle.h) where the
//               triangle's solid angle is at least kAdaptiveMinSolidAngle, else by area.
//               Spherical sampling costs some 150 ns more per sample and gains little
//               where area sampling's density is nearly uniform in solid angle anyway:
//               measured in bench/README.md (Triangle lights by solid angle).
//   SolidAngle  uniformly in solid angle wherever that is stable (3e-4 to 6.22 sr).
//   Area        uniformly in area (the lecture's area form, sec. 2).
enum class TriangleSampling { Adaptive, SolidAngle, Area };

// Adaptive's threshold (sr), on the estimate area x cos / distance^2 from the centroid
// (nearEnoughForSphericalSampling): on cornell no triangle light is sampled spherically
// from most of the room at this value; on lens.scene's large panel nearly all are.
constexpr float kAdaptiveMinSolidAngle = 0.1f;

class LightSet {
public:
    explicit LightSet(const Scene& scene, LightSelection selection = LightSelection::Auto,
                      TriangleSampling triangles = TriangleSampling::Adaptive,
                      EnvironmentSampling environment = EnvironmentSampling::Importance);

    bool empty() const { return lights_.empty(); }
    size_t size() const { return lights_.size(); }
    // Bytes of the light list and the selection table (render --stats).
    size_t bytes() const {
        return lights_.capacity() * sizeof(Light) + select_.size() * (sizeof(float) + sizeof(double)) + tree_.bytes() +
               environment_.bytes();
    }
    // Whether the environment map is one of the lights (it has power).
    bool hasEnvironment() const { return hasEnvironment_; }
    EnvironmentSampling environmentSampling() const { return environmentSampling_; }
    // The selection in use: never Auto (resolved by the constructor).
    LightSelection selection() const { return selection_; }
    // Nodes of the light tree (0 unless the selection is Tree).
    size_t treeNodes() const { return tree_.nodeCount(); }
    TriangleSampling triangleSampling() const { return triangleSampling_; }

    // Picks one light (by power, uniformly or by the tree from p) and a point on it, as seen from p.
    // False when the chosen light cannot light p (back side, zero distance).
    // With LightSelection::All, use sampleLight for each light instead.
    bool sample(const Vec3& p, float uSelect, Vec2 u, LightSample& out) const;
    // A point on light i, its density not multiplied by any selection probability
    // (the selection probability is 1 under LightSelection::All).
    bool sampleLight(size_t i, const Vec3& p, Vec2 u, LightSample& out) const;

    // Solid-angle density with which sample() would have produced the direction from
    // `from` to the point pLight with geometric normal nLight on emitting primitive prim.
    // Where emitters overlap coplanar, the density of the one that owns pLight.
    // For a triangle sampled by solid angle from `from`, 1 / solid angle (times the selection).
    float pdfArea(uint32_t prim, const Vec3& from, const Vec3& pLight, const Vec3& nLight) const;
    // The solid angle of emitting triangle prim seen from p if sample() picks a point on it
    // by solid angle from there, else 0 (by area, or not a triangle): the one choice that
    // sampleArea and pdfArea both make.
    float sphericalSolidAngle(uint32_t prim, const Vec3& p) const;
    // Density with which sample() produces background direction dir (unit): the same for
    // every direction of a constant background, the map's density for an environment.
    float pdfBackground(const Vec3& dir) const {
        return hasEnvironment_ ? backgroundPick_ * environment_.pdfW(dir) : backgroundPdf_;
    }

    // Selection probability of emitting primitive prim (which must be a light) by
    // sample() from `from` (only the tree's depends on it).
    float selectionProbability(uint32_t prim, const Vec3& from) const;

private:
    enum class Kind : uint8_t { Area, Point, Directional, Background };
    // What sampling a triangle light reads of its triangle: the corners, and the centroid
    // and (p1 - p0) x (p2 - p0) of the first test of solid-angle sampling.
    struct TriangleGeometry {
        Vec3 p[3];
        Vec3 centroid, doubledAreaNormal;
    };
    struct Light {
        Kind kind;
        uint32_t index;  // primitive id, or index into the scene's point/directional lists
        // An area light's area and a triangle light's unit normal, which every light
        // sample needs: the values primitiveArea and surfaceAt compute, kept (zero where
        // they do not apply).
        Vec3 normal{0.0f};
        float area = 0.0f;
        TriangleGeometry triangle{};  // a triangle light's, kept: read without the vertex indices
    };
    TriangleGeometry triangleGeometry(uint32_t prim) const;
    float sphericalSolidAngle(const TriangleGeometry& triangle, const Vec3& p) const;

    bool sampleArea(const Light& light, const Vec3& p, Vec2 u, LightSample& out) const;
    float pickProbability(size_t i) const;
    // Under LightSelection::Tree: the tree's pick among the finite lights, or the choice
    // by power between the tree (its lights' total power) and each light at infinity.
    bool sampleTree(const Vec3& p, float uSelect, Vec2 u, LightSample& out) const;
    void buildTree(const std::vector<double>& power);
    // The light of emitting primitive prim (an exact duplicate's: the copy listed).
    uint32_t lightOf(uint32_t prim) const;
    void findCoplanarOverlaps();
    // The emitting triangle whose emission at point q of emitting primitive prim counts:
    // prim itself, unless it overlaps lower-numbered emitters coplanar there.
    uint32_t ownerAt(uint32_t prim, const Vec3& q) const;

    const Scene& scene_;
    LightSelection selection_;
    TriangleSampling triangleSampling_;
    std::vector<Light> lights_;
    Distribution1D select_;   // by power; empty when there is one light or no choice by power
                              // (under Tree: the tree, then each light at infinity; empty if none)
    LightTree tree_;          // under Tree: over the finite lights, lights_[0, treeLights_)
    size_t treeLights_ = 0;
    size_t areaLights_ = 0;   // lights_[0, areaLights_) are the area lights, by primitive id
    std::unordered_map<uint32_t, uint32_t> duplicateOf_;  // exact duplicate emitter -> its light
    double totalPower_ = 0.0;
    float backgroundPdf_ = 0.0f;   // a constant background's density (selection included)
    float backgroundPick_ = 0.0f;  // the background's selection probability
    EnvironmentSampling environmentSampling_;
    EnvironmentLight environment_;  // only with an environment map of non-zero power
    bool hasEnvironment_ = false;
    // Emitting triangles that overlap others coplanar, emitting to the same side(s):
    // rays see one surface there, emitting once, but each emitter's samples would count
    // it. The lowest-numbered emitter containing a point owns it: the others' samples
    // there are rejected, and a ray's hit there gets the owner's density, so light
    // sampling counts the surface once and MIS sees the density it really has.
    // Triangle -> the lower-numbered emitting triangles it overlaps; empty in scenes
    // without such overlaps (the common case costs one test).
    std::unordered_map<uint32_t, std::vector<uint32_t>> coveredBy_;
};

// Power of each kind of light, the quantity lights are chosen by: the average over
// RGB of Phi. Directional and background lights use the scene's bounding sphere.
double areaLightPower(const Material& m, float area);

}  // namespace rt
