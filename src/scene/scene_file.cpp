#include "scene/scene_file.h"

#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/input_error.h"
#include "scene/instance.h"
#include "scene/mesh_file.h"
#include "scene/tokens.h"
#include "scene/triangulate.h"

namespace rt {

namespace fs = std::filesystem;

namespace {

constexpr long long kMaxResolution = 16384;

class SceneFileParser {
public:
    SceneFileParser(const std::string& path, Scene& scene, std::vector<std::string>& warnings)
        : path_(path), dir_(fs::path(path).parent_path()), scene_(scene), warnings_(warnings) {}

    void run() {
        const TextFile file = readTextFile(path_, "scene");
        LineSplitter lines(file.text);
        std::string_view line;
        std::vector<std::string_view> words;
        bool anyStatement = false;
        while (lines.next(line)) {
            splitWords(line.substr(0, line.find('#')), words);
            if (words.empty()) continue;
            anyStatement = true;
            statement(words, lines.lineNumber());
        }
        if (!anyStatement) throw InputError(path_, 0, "empty scene file");
        if (!anyGeometry_) throw InputError(path_, 0, "no geometry (mesh, instance, sphere, triangle or quad)");
        flattenEmissiveInstances(scene_);  // the light set sees the scene's own triangles only
    }

private:
    using Parse = void (SceneFileParser::*)(WordCursor&);
    struct Statement {
        const char* keyword;
        const char* usage;
        Parse parse;
    };

    void statement(const std::vector<std::string_view>& words, int line) {
        static const Statement kStatements[] = {
            {"camera",
             "camera eye X Y Z (target X Y Z | forward X Y Z) [up X Y Z] [fov DEGREES] [aperture RADIUS] "
             "[focus DISTANCE]",
             &SceneFileParser::camera},
            {"film", "film WIDTH HEIGHT", &SceneFileParser::film},
            {"background", "background R G B", &SceneFileParser::background},
            {"environment", "environment PATH.hdr|PATH.pfm [scale S] [rotate DEGREES]", &SceneFileParser::environment},
            {"material",
             "material NAME [kd C] [ks C] [ns N] [km C] [ior X] [roughness R] [metallic M] [ke C] [two-sided]",
             &SceneFileParser::material},
            {"mesh", "mesh PATH [material NAME] [scale S] [rotate AX AY AZ DEGREES] [translate X Y Z]",
             &SceneFileParser::mesh},
            {"instance", "instance PATH [material NAME] [scale S] [rotate AX AY AZ DEGREES] [translate X Y Z]",
             &SceneFileParser::instance},
            {"sphere", "sphere CX CY CZ RADIUS MATERIAL", &SceneFileParser::sphere},
            {"triangle", "triangle X Y Z  X Y Z  X Y Z  MATERIAL", &SceneFileParser::triangle},
            {"quad", "quad X Y Z  X Y Z  X Y Z  X Y Z  MATERIAL", &SceneFileParser::quad},
            {"point-light", "point-light X Y Z intensity C", &SceneFileParser::pointLight},
            {"directional-light", "directional-light DX DY DZ irradiance C", &SceneFileParser::directionalLight},
        };
        WordCursor in(path_, line, words, 1);
        for (const Statement& s : kStatements) {
            if (words[0] != s.keyword) continue;
            in.setUsage(s.usage);
            (this->*s.parse)(in);
            in.expectEnd();
            return;
        }
        in.fail("unknown keyword " + inQuotes(words[0]));
    }

    // Options of camera, material and mesh: each name at most once.
    static std::string_view option(WordCursor& in, std::set<std::string_view>& seen) {
        const std::string_view name = in.word("option");
        if (!seen.insert(name).second) in.fail("duplicate option " + inQuotes(name));
        return name;
    }

    static void once(WordCursor& in, int& firstLine, const char* what) {
        if (firstLine) in.fail(std::string(what) + " redefined (first on line " + std::to_string(firstLine) + ")");
        firstLine = in.line();
    }

    static Spectrum nonNegative(WordCursor& in, const char* what) {
        const Spectrum c = in.color();
        if (c.x < 0.0f || c.y < 0.0f || c.z < 0.0f) in.fail(std::string("negative ") + what);
        return c;
    }

    static float unitInterval(WordCursor& in, const char* what) {
        const float x = in.number();
        if (!(x >= 0.0f && x <= 1.0f)) in.fail(std::string(what) + " must be in [0, 1]");
        return x;
    }

    static Vec3 direction(WordCursor& in, const char* what) {
        const Vec3 d = in.vec3();
        const float length = glm::length(d);
        if (!(length > 0.0f) || !std::isfinite(length)) in.fail(std::string(what) + " is zero");
        return d / length;
    }

    uint32_t materialRef(WordCursor& in) {
        const std::string_view name = in.word("material name");
        const auto it = materials_.find(name);
        if (it == materials_.end()) in.fail("unknown material " + inQuotes(name) + " (define it above its use)");
        return it->second.index;
    }

    void camera(WordCursor& in) {
        once(in, cameraLine_, "camera");
        std::optional<Vec3> eye, target, forward;
        Vec3 up(0.0f, 1.0f, 0.0f);
        float fov = 45.0f, aperture = 0.0f;
        std::optional<float> focus;
        std::set<std::string_view> seen;
        while (!in.atEnd()) {
            const std::string_view name = option(in, seen);
            if (name == "eye") eye = in.vec3();
            else if (name == "target") target = in.vec3();
            else if (name == "forward") forward = direction(in, "forward");
            else if (name == "up") up = direction(in, "up");
            else if (name == "fov") fov = in.number();
            else if (name == "aperture") aperture = in.number();
            else if (name == "focus") focus = in.number();
            else in.fail("unknown camera option " + inQuotes(name));
        }
        if (!eye) in.failMissing("eye X Y Z");
        if (target && forward) in.fail("give target or forward, not both");
        if (!target && !forward) in.failMissing("target X Y Z (or forward X Y Z)");
        const Vec3 view = target ? *target - *eye : *forward;
        const float distance = glm::length(view);
        if (!(distance > 0.0f)) in.fail("target equals eye");
        if (!(glm::length(glm::cross(view / distance, up)) > 1e-6f)) in.fail("up is parallel to the view direction");
        if (!(fov > 0.0f && fov < 180.0f)) in.fail("fov must be between 0 and 180 degrees, not " + formatNumber(fov));
        if (aperture < 0.0f) in.fail("aperture must be >= 0");
        if (focus && !(*focus > 0.0f)) in.fail("focus must be > 0");
        if (aperture > 0.0f && !focus && !target) in.failMissing("focus DISTANCE (aperture without a target)");
        Camera& c = scene_.camera;
        c.eye = *eye;
        c.forward = view / distance;
        c.up = up;
        c.vfovDegrees = fov;
        c.lensRadius = aperture;
        c.focusDistance = focus ? *focus : distance;
        scene_.cameraSet = true;
    }

    void film(WordCursor& in) {
        once(in, filmLine_, "film");
        const long long width = in.integer(), height = in.integer();
        for (const long long size : {width, height})
            if (size < 1 || size > kMaxResolution)
                in.fail("film size must be 1 to " + std::to_string(kMaxResolution) + ", not " + std::to_string(size));
        scene_.camera.width = int(width);
        scene_.camera.height = int(height);
    }

    void background(WordCursor& in) {
        once(in, backgroundLine_, "background");
        if (environmentLine_) in.fail(excludeEachOther("environment", environmentLine_));
        scene_.background = nonNegative(in, "background radiance");
    }

    static std::string excludeEachOther(const char* other, int line) {
        return "background and environment exclude each other (" + std::string(other) + " on line " +
               std::to_string(line) + ")";
    }

    void environment(WordCursor& in) {
        once(in, environmentLine_, "environment");
        if (backgroundLine_) in.fail(excludeEachOther("background", backgroundLine_));
        const std::string given(in.word("environment image path"));
        float scale = 1.0f, rotation = 0.0f;
        std::set<std::string_view> seen;
        while (!in.atEnd()) {
            const std::string_view opt = option(in, seen);
            if (opt == "scale") {
                scale = in.number();
                if (!(scale > 0.0f) || !std::isfinite(scale)) in.fail("scale must be > 0");
            } else if (opt == "rotate") {
                rotation = in.number();
                if (!std::isfinite(rotation)) in.fail("rotate must be finite");
            } else {
                in.fail("unknown environment option " + inQuotes(opt));
            }
        }
        const fs::path file = dir_ / given;
        std::error_code ec;
        const fs::file_status st = fs::status(file, ec);
        if (st.type() == fs::file_type::not_found)
            in.fail("cannot read environment " + inQuotes(given) + ": no such file");
        if (st.type() == fs::file_type::directory) in.fail("environment " + inQuotes(given) + " is a directory");
        scene_.environment = loadEnvironmentMap(file.string(), scale, rotation);
    }

    void material(WordCursor& in) {
        const std::string_view name = in.word("material name");
        if (const auto it = materials_.find(name); it != materials_.end())
            in.fail("material " + inQuotes(name) + " redefined (first on line " +
                    std::to_string(it->second.line) + ")");
        Material m;
        m.name = std::string(name);
        bool kmGiven = false;
        std::set<std::string_view> seen;
        while (!in.atEnd()) {
            const std::string_view opt = option(in, seen);
            if (opt == "kd") m.kd = nonNegative(in, "kd");
            else if (opt == "ks") m.ks = nonNegative(in, "ks");
            else if (opt == "km") {
                m.km = nonNegative(in, "km");
                kmGiven = true;
            } else if (opt == "ke") m.ke = nonNegative(in, "ke");
            else if (opt == "two-sided") m.twoSidedEmission = true;
            else if (opt == "ns") {
                m.ns = in.number();
                if (m.ns < 0.0f) in.fail("ns must be >= 0");
            } else if (opt == "ior") {
                m.ior = in.number();
                if (!(m.ior > 0.0f)) in.fail("ior must be > 0");
            } else if (opt == "roughness") {
                m.roughness = unitInterval(in, "roughness");
            } else if (opt == "metallic") {
                m.metallic = unitInterval(in, "metallic");
            } else {
                in.fail("unknown material option " + inQuotes(opt));
            }
        }
        if (m.metallicRoughness() && (seen.count("ks") || seen.count("km") || seen.count("ior") || seen.count("ns")))
            in.fail("metallic makes kd the base colour of glTF's metallic-roughness model: no ks, ns, km or ior");
        if (m.ior > 0.0f && !kmGiven) m.km = Spectrum(1.0f);  // "ior" alone means clear glass
        if (seen.count("roughness") && !m.metallicRoughness() && !(m.ior > 0.0f) && !kmGiven)
            in.fail("roughness needs km, ior or metallic (a rough mirror, rough glass or metallic-roughness)");
        const Spectrum sum = m.kd + m.ks + m.km;
        // A little slack for sums like 0.3 + 0.7 that round above 1.
        if (maxComponent(sum) > 1.0f + 1e-5f)
            in.fail("kd+ks+km = " + formatNumber(maxComponent(sum)) +
                    " > 1 (it must not reflect more than it receives)");
        materials_.emplace(m.name, MaterialEntry{scene_.addMaterial(m), in.line()});
    }

    // A mesh's placement: the options mesh and instance share.
    struct Placement {
        std::optional<uint32_t> material;
        glm::mat4 transform{1.0f};
    };

    // Reads the options after the path; `mirrors`: a negative scale is allowed (and
    // mirrors the mesh), else the scale must be > 0.
    Placement placement(WordCursor& in, const char* statement, bool mirrors) {
        Placement p;
        float scale = 1.0f;
        glm::mat4 rotation(1.0f);
        Vec3 translation(0.0f);
        std::set<std::string_view> seen;
        while (!in.atEnd()) {
            const std::string_view opt = option(in, seen);
            if (opt == "material") {
                p.material = materialRef(in);
            } else if (opt == "scale") {
                scale = in.number();
                if (mirrors && scale == 0.0f) in.fail("scale must not be 0 (the transform would be singular)");
                if (!mirrors && !(scale > 0.0f)) in.fail("scale must be > 0");
            } else if (opt == "rotate") {
                const Vec3 axis = direction(in, "rotation axis");
                rotation = glm::rotate(glm::mat4(1.0f), glm::radians(in.number()), axis);
            } else if (opt == "translate") {
                translation = in.vec3();
            } else {
                in.fail("unknown " + std::string(statement) + " option " + inQuotes(opt));
            }
        }
        // Scale first, then rotate, then translate, whatever order they are written in.
        p.transform = glm::translate(glm::mat4(1.0f), translation) * rotation * glm::scale(glm::mat4(1.0f), Vec3(scale));
        return p;
    }

    // The mesh file a mesh or instance line names, checked to exist.
    fs::path meshFile(WordCursor& in, const std::string& given) const {
        const fs::path file = dir_ / given;
        std::error_code ec;
        const fs::file_status st = fs::status(file, ec);
        if (st.type() == fs::file_type::not_found) in.fail("cannot read mesh " + inQuotes(given) + ": no such file");
        if (st.type() == fs::file_type::directory) in.fail("mesh " + inQuotes(given) + " is a directory");
        return file;
    }

    void mesh(WordCursor& in) {
        const std::string given(in.word("mesh path"));
        const Placement p = placement(in, "mesh", false);
        ObjOptions options;
        options.material = p.material;
        options.transform = p.transform;
        loadMeshFile(meshFile(in, given).string(), scene_, warnings_, options);
        anyGeometry_ = true;
    }

    void instance(WordCursor& in) {
        const std::string given(in.word("mesh path"));
        const Placement p = placement(in, "instance", true);
        const Affine toWorld = Affine::fromMatrix(p.transform);
        const float det = toWorld.determinant();
        if (det == 0.0f) in.fail("the instance transform is singular");
        if (!std::isfinite(det)) in.fail("the instance transform overflows float");
        const uint32_t prototype = prototypeOf(meshFile(in, given));
        scene_.instances.push_back(makeInstance(prototype, toWorld, p.material.value_or(kPrototypeMaterial)));
        anyGeometry_ = true;
    }

    // The prototype of a mesh file, loaded (with its MTL materials, into the scene's) at
    // the first instance line that names it.
    uint32_t prototypeOf(const fs::path& file) {
        const std::string key = file.lexically_normal().string();
        if (const auto it = prototypes_.find(key); it != prototypes_.end()) return it->second;
        Scene mesh;
        loadMeshFile(file.string(), mesh, warnings_);
        mesh.indexUvsByVertex();  // while the mesh has its materials
        // Materials and textures move to the scene (so materialAt and lookups find them
        // there), one image per file and use as in loadObj; positions, normals and uvs
        // stay with the mesh.
        std::vector<uint32_t> textureIndex;
        for (Texture& t : mesh.textures) {
            uint32_t index = scene_.findTexture(t.path(), t.use());
            if (index == kNoTexture) {
                index = uint32_t(scene_.textures.size());
                scene_.textures.push_back(std::move(t));
            }
            textureIndex.push_back(index);
        }
        mesh.textures.clear();
        for (Material& m : mesh.materials)
            for (TextureRef* ref : m.textures.refs())
                if (ref->present()) ref->texture = textureIndex[ref->texture];
        const auto materialBase = uint32_t(scene_.materials.size());
        scene_.materials.insert(scene_.materials.end(), mesh.materials.begin(), mesh.materials.end());
        mesh.materials.clear();
        for (Triangle& tri : mesh.triangles) tri.material += materialBase;
        scene_.degenerateSkipped += mesh.degenerateSkipped;
        mesh.indexNormalsByVertex();
        mesh.shrinkToFit();
        const auto index = uint32_t(scene_.prototypes.size());
        scene_.prototypes.push_back(std::make_shared<const Scene>(std::move(mesh)));
        prototypes_.emplace(key, index);
        return index;
    }

    void sphere(WordCursor& in) {
        Sphere s;
        s.center = in.vec3();
        s.radius = in.number();
        if (!(s.radius > 0.0f)) in.fail("sphere radius must be > 0, not " + formatNumber(s.radius));
        s.material = materialRef(in);
        scene_.spheres.push_back(s);
        anyGeometry_ = true;
    }

    // Adds the polygon of corners (in order; their winding gives the front side).
    void polygon(WordCursor& in, size_t corners, const char* what) {
        std::vector<Vec3> points;
        for (size_t i = 0; i < corners; ++i) points.push_back(in.vec3());
        const uint32_t material = materialRef(in);
        const auto base = uint32_t(scene_.positions.size());
        scene_.positions.insert(scene_.positions.end(), points.begin(), points.end());
        std::vector<std::array<uint32_t, 3>> triangles;
        triangulatePolygon(points, triangles);  // cannot fail below kMaxEarClipVertices
        size_t added = 0;
        for (const std::array<uint32_t, 3>& t : triangles) {
            Triangle tri;
            tri.v = {base + t[0], base + t[1], base + t[2]};
            tri.material = material;
            added += scene_.addTriangle(tri);
        }
        if (added < triangles.size())
            warnings_.push_back(path_ + ":" + std::to_string(in.line()) + ": degenerate " + what + " skipped");
        anyGeometry_ = true;
    }

    void triangle(WordCursor& in) { polygon(in, 3, "triangle"); }
    void quad(WordCursor& in) { polygon(in, 4, "quad (or part of it)"); }

    static void keyword(WordCursor& in, const char* expected) {
        const std::string_view w = in.word(expected);
        if (w != expected) in.fail(std::string("expected '") + expected + "', not " + inQuotes(w));
    }

    void pointLight(WordCursor& in) {
        PointLight light;
        light.position = in.vec3();
        keyword(in, "intensity");
        light.intensity = nonNegative(in, "intensity");
        scene_.pointLights.push_back(light);
    }

    void directionalLight(WordCursor& in) {
        DirectionalLight light;
        light.direction = direction(in, "light direction");
        keyword(in, "irradiance");
        light.irradiance = nonNegative(in, "irradiance");
        scene_.directionalLights.push_back(light);
    }

    struct MaterialEntry {
        uint32_t index;
        int line;
    };

    const std::string& path_;
    const fs::path dir_;
    Scene& scene_;
    std::vector<std::string>& warnings_;
    std::map<std::string, MaterialEntry, std::less<>> materials_;
    std::map<std::string, uint32_t> prototypes_;  // mesh file -> its prototype
    int cameraLine_ = 0, filmLine_ = 0, backgroundLine_ = 0, environmentLine_ = 0;
    bool anyGeometry_ = false;
};

}  // namespace

void loadSceneFile(const std::string& path, Scene& scene, std::vector<std::string>& warnings) {
    SceneFileParser(path, scene, warnings).run();
}

}  // namespace rt
