// The small Cornell test set, with exactly the numbers of shared/scenes/SMALL-CORNELL.md so
// results compare with other renderers on identical input. World: +z up, +y from the camera
// into the box, +x right (green wall at x < 0, on the left). The front (y = yF) is open.
// The set is usually rendered with max path length 10; that limit is not made a default here.
#include <iterator>

#include "scene/builtin_family.h"

namespace rt::builtin {
namespace {

// The document's material table. Its ids 0 and 1 (one per emitter triangle, otherwise
// equal) are both Light; other ids are the document's minus one.
enum SmallMaterial : uint32_t { Light, GlossyFloor, Green, Red, White, Mirror, Glass, Blue, kMaterialCount };

// Le = (3/pi) * (ceiling area 6.5538 / emitter area 0.25): the power of a whole ceiling of radiance 3/pi.
constexpr float kLightLe = 25.03329895614464f;

struct MaterialRow {
    const char* name;
    Spectrum kd, ks;
    float ns;
    Spectrum km;
    float ior;
    Spectrum ke;
};

const Spectrum kNone(0.0f);
const MaterialRow kMaterials[] = {
    {"light", kNone, kNone, 1.0f, kNone, -1.0f, Spectrum(kLightLe)},  // reflects nothing
    {"glossy floor", Spectrum(0.1f), Spectrum(0.7f), 90.0f, kNone, -1.0f, kNone},
    {"green", Spectrum(0.156863f, 0.803922f, 0.172549f), kNone, 1.0f, kNone, -1.0f, kNone},
    {"red", Spectrum(0.803922f, 0.152941f, 0.152941f), kNone, 1.0f, kNone, -1.0f, kNone},
    {"white", Spectrum(0.803922f), kNone, 1.0f, kNone, -1.0f, kNone},
    {"mirror", kNone, kNone, 1.0f, Spectrum(1.0f), -1.0f, kNone},  // ior < 0: no Fresnel
    {"glass", kNone, kNone, 1.0f, Spectrum(1.0f), 1.6f, kNone},
    {"blue", Spectrum(0.156863f, 0.172549f, 0.803922f), kNone, 1.0f, kNone, -1.0f, kNone},
};
static_assert(std::size(kMaterials) == kMaterialCount, "one row per SmallMaterial");

enum class Objects { None, LargeMirror, SmallPair };
enum class Lighting { Sun, Area, Point, Background };

struct Variant {
    BuiltinSceneInfo info;
    bool glossy;  // glossy floor and blue back wall, else both white
    Objects objects;
    Lighting lighting;
};

// The document's scenes 0, 1, 2, 3, m1 and m449, in that order.
const Variant kVariants[] = {
    {{"cornell-sun",
      "small Cornell set (usually max path length 10): glossy floor, blue back wall, small mirror "
      "and glass spheres; directional sun of irradiance (10, 4, 0) through the open front; the "
      "light box hangs unlit"},
     true, Objects::SmallPair, Lighting::Sun},
    {{"cornell-mirror-area",
      "small Cornell set (usually max path length 10): glossy floor, blue back wall, one large "
      "mirror sphere; ceiling light box (area light)"},
     true, Objects::LargeMirror, Lighting::Area},
    {{"cornell-point",
      "small Cornell set (usually max path length 10): glossy floor, blue back wall, small mirror "
      "and glass spheres; point light of power 70 under the ceiling, no light box"},
     true, Objects::SmallPair, Lighting::Point},
    {{"cornell-background",
      "small Cornell set (usually max path length 10): glossy floor, blue back wall, small mirror "
      "and glass spheres; constant sky-blue background light through the open front; the light "
      "box hangs unlit"},
     true, Objects::SmallPair, Lighting::Background},
    {{"cornell-area-diffuse",
      "small Cornell set (usually max path length 10): all-diffuse box (white floor and back wall), "
      "no objects; ceiling light box (area light)"},
     false, Objects::None, Lighting::Area},
    {{"cornell-area-spheres",
      "small Cornell set (usually max path length 10): glossy floor, blue back wall, small mirror "
      "and glass spheres; ceiling light box (area light)"},
     true, Objects::SmallPair, Lighting::Area},
};

// Corners of an axis-aligned box in the document's numbering: 0-3 at y = yBack, 4-7 at
// y = yFront; 0, 1, 4, 5 at z = zLow; 0, 3, 4, 7 at x = xLow.
std::array<Vec3, 8> boxCorners(float xLow, float xHigh, float yFront, float yBack, float zLow, float zHigh) {
    return {{{xLow, yBack, zLow}, {xHigh, yBack, zLow}, {xHigh, yBack, zHigh}, {xLow, yBack, zHigh},
             {xLow, yFront, zLow}, {xHigh, yFront, zLow}, {xHigh, yFront, zHigh}, {xLow, yFront, zHigh}}};
}

enum class Part { Floor, Back, Ceiling, Left, Right, LightSide, LightBottom };

struct PartTriangle {
    std::array<uint32_t, 3> corners;  // into its box's corners, in the document's vertex order
    Part part;
};

// cb[0..7]; every normal faces into the box. Insertion order as in the document.
const PartTriangle kRoomTriangles[] = {
    {{0, 4, 5}, Part::Floor},   {{5, 1, 0}, Part::Floor},   {{0, 1, 2}, Part::Back},
    {{2, 3, 0}, Part::Back},    {{2, 6, 7}, Part::Ceiling}, {{7, 3, 2}, Part::Ceiling},
    {{3, 7, 4}, Part::Left},    {{4, 0, 3}, Part::Left},    {{1, 5, 6}, Part::Right},
    {{6, 2, 1}, Part::Right},
};

// lb[0..7]; sides face out into the room, the bottom (the emitter) faces down.
const PartTriangle kLightBoxTriangles[] = {
    {{0, 2, 1}, Part::LightSide},   {{2, 0, 3}, Part::LightSide}, {{3, 4, 7}, Part::LightSide},
    {{4, 3, 0}, Part::LightSide},   {{1, 6, 5}, Part::LightSide}, {{6, 1, 2}, Part::LightSide},
    {{4, 5, 6}, Part::LightSide},   {{6, 7, 4}, Part::LightSide}, {{0, 5, 4}, Part::LightBottom},
    {{5, 0, 1}, Part::LightBottom},
};

struct SphereRow {
    Objects set;  // the object set it belongs to
    Vec3 center;
    float radius;
    SmallMaterial material;
};

// Float32 values of the document. All touch the floor (z = -1.28002).
const SphereRow kSpheres[] = {
    {Objects::LargeMirror, {0.00972998f, 0.02453005f, -0.48002f}, 0.8f, Mirror},
    {Objects::SmallPair, {-0.53885001f, 0.02453005f, -0.78002f}, 0.5f, Mirror},
    {Objects::SmallPair, {0.55830997f, 0.02453005f, -0.78002f}, 0.5f, Glass},
};

SmallMaterial materialOf(Part part, const Variant& v) {
    switch (part) {
        case Part::Floor: return v.glossy ? GlossyFloor : White;
        case Part::Back: return v.glossy ? Blue : White;
        case Part::Ceiling: return White;
        case Part::Left: return Green;
        case Part::Right: return Red;
        case Part::LightSide: return White;
        case Part::LightBottom: return v.lighting == Lighting::Area ? Light : White;
    }
    return White;  // unreachable: every Part is handled above
}

// Adds each table material on first use only, so a scene that emits nothing has no emitting
// material for later stages to find.
class MaterialIds {
public:
    explicit MaterialIds(Scene& scene) : scene_(scene) { ids_.fill(kUnused); }
    uint32_t operator()(SmallMaterial m) {
        if (ids_[m] == kUnused) {
            const MaterialRow& row = kMaterials[m];
            Material mat;
            mat.name = row.name;
            mat.kd = row.kd;
            mat.ks = row.ks;
            mat.ns = row.ns;
            mat.km = row.km;
            mat.ior = row.ior;
            mat.ke = row.ke;
            ids_[m] = scene_.addMaterial(mat);
        }
        return ids_[m];
    }

private:
    static constexpr uint32_t kUnused = 0xffffffffu;
    Scene& scene_;
    std::array<uint32_t, kMaterialCount> ids_;
};

template <size_t N>
void addPartTriangles(Scene& scene, const std::array<Vec3, 8>& corners, const PartTriangle (&tris)[N],
                      const Variant& v, MaterialIds& materials) {
    const uint32_t base = addPoints(scene, corners.data(), corners.size());
    for (const PartTriangle& t : tris)
        addTriangle(scene, base + t.corners[0], base + t.corners[1], base + t.corners[2],
                    materials(materialOf(t.part, v)));
}

void build(const Variant& v, Scene& scene) {
    scene.name = v.info.name;
    MaterialIds materials(scene);

    addPartTriangles(scene, boxCorners(-1.27029f, 1.28975f, -1.25549f, 1.30455f, -1.28002f, 1.28002f),
                     kRoomTriangles, v, materials);
    // A 0.5 x 0.5 x 0.02 white box flush under the ceiling, in every variant but the point light.
    if (v.lighting != Lighting::Point)
        addPartTriangles(scene, boxCorners(-0.25f, 0.25f, -0.25f, 0.25f, 1.26002f, 1.28002f),
                         kLightBoxTriangles, v, materials);

    for (const SphereRow& row : kSpheres)
        if (row.set == v.objects) {
            Sphere s;
            s.center = row.center;
            s.radius = row.radius;
            s.material = materials(row.material);
            scene.spheres.push_back(s);
        }

    switch (v.lighting) {
        case Lighting::Sun:
            // Travels down, back and left: it comes from the front, right and above.
            scene.directionalLights.push_back({glm::normalize(Vec3(-1.0f, 1.5f, -1.0f)), Spectrum(10.0f, 4.0f, 0.0f)});
            break;
        case Lighting::Point:
            // 70 / (4 pi): a total power of 70.
            scene.pointLights.push_back({Vec3(0.0f, -0.5f, 1.0f), Spectrum(70.0f / (4.0f * kPi))});
            break;
        case Lighting::Background:
            scene.background = Spectrum(135.0f, 206.0f, 250.0f) / 255.0f;
            break;
        case Lighting::Area:
            break;  // the emitting light-box bottom is the light
    }

    // Horizontal FOV 45 degrees with the same focal factor on both axes, so at 512x512 the
    // vertical FOV is 45 degrees too. Forward is 0.9999995 long; rays normalise it.
    Camera& cam = scene.camera;
    cam.eye = Vec3(-0.0439815f, -4.12529f, 0.222539f);
    cam.forward = Vec3(0.00688625f, 0.998505f, -0.0542161f);
    cam.up = Vec3(3.73896e-4f, 0.0542148f, 0.998529f);
    cam.vfovDegrees = 45.0f;
    cam.width = 512;
    cam.height = 512;
    scene.cameraSet = true;
}

const std::vector<BuiltinSceneInfo>& scenes() {
    static const std::vector<BuiltinSceneInfo> list = [] {
        std::vector<BuiltinSceneInfo> infos;
        for (const Variant& v : kVariants) infos.push_back(v.info);
        return infos;
    }();
    return list;
}

bool make(const std::string& name, Scene& scene) {
    for (const Variant& v : kVariants)
        if (name == v.info.name) {
            build(v, scene);
            return true;
        }
    return false;
}

}  // namespace

const Family kSmallCornellFamily{&scenes, &make};

}  // namespace rt::builtin
