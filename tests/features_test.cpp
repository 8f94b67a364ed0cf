// Scene features (scene/features.h), the kernels chosen from them (integrator/kernel.h),
// what render --explain says is left out, and specialised against generic kernels.
#include <doctest/doctest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "app/summary.h"
#include "integrator/kernel.h"
#include "integrator/path.h"
#include "light/light_set.h"
#include "render_harness.h"
#include "scene/builtin.h"
#include "scene/features.h"
#include "scene/obj_loader.h"
#include "scratch_dir.h"

namespace rt {
namespace {

Features featuresOf(const Scene& scene) { return detectFeatures(scene, LightSet(scene)); }

Scene builtin(const std::string& name) {
    Scene s;
    REQUIRE(makeBuiltinScene(name, s));
    return s;
}

bool mentions(const std::vector<Omission>& omitted, const std::string& what) {
    for (const Omission& o : omitted)
        if (o.what.find(what) != std::string::npos) return true;
    return false;
}

// Expected features of one built-in scene, from its description (builtin_*.cpp).
struct Expected {
    const char* name;
    const char* bsdfs;
    const char* lights;
    size_t lightCount;
    bool spheres;
    const char* kernel;
};

const Expected kBuiltins[] = {
    {"cornell", "diffuse", "area triangles", 2, false, "diffuse+area-lights"},
    {"cornell-sun", "diffuse, glossy, mirror, dielectric", "directional", 1, true, "one-light+smooth"},
    {"cornell-mirror-area", "diffuse, glossy, mirror", "area triangles", 2, true, "area-lights+smooth"},
    {"cornell-point", "diffuse, glossy, mirror, dielectric", "point", 1, true, "one-light+smooth"},
    {"cornell-background", "diffuse, glossy, mirror, dielectric", "background", 1, true, "one-light+smooth"},
    {"cornell-area-diffuse", "diffuse", "area triangles", 2, false, "diffuse+area-lights"},
    {"cornell-area-spheres", "diffuse, glossy, mirror, dielectric", "area triangles", 2, true, "area-lights+smooth"},
    {"many-lights", "diffuse", "area triangles", 2688, false, "diffuse+area-lights"},
    {"cornell-tessellated", "diffuse", "area triangles", 8192, false, "diffuse+area-lights"},
};

}  // namespace

TEST_CASE("features: every built-in scene, and the kernel chosen for it") {
    CHECK(builtinScenes().size() == std::size(kBuiltins));  // a new scene needs its row here
    for (const Expected& e : kBuiltins) {
        CAPTURE(e.name);
        const Scene s = builtin(e.name);
        const Features f = featuresOf(s);
        CHECK(bsdfKindsText(f) == e.bsdfs);
        CHECK(lightKindsText(f) == e.lights);
        CHECK(f.lightCount == e.lightCount);
        CHECK((f.spheres > 0) == e.spheres);
        CHECK(f.triangles == s.triangles.size());
        CHECK(!f.smoothNormals);
        CHECK(!f.thinLens);
        CHECK(f.lightTable == (e.lightCount > 1 && e.lightCount < kLightTreeMinLights));
        CHECK(std::string(f.lightSelection) == (e.lightCount < kLightTreeMinLights ? "power" : "tree"));
        CHECK((f.lightTreeNodes > 0) == (e.lightCount >= kLightTreeMinLights));
        CHECK(kernelName(kernelNeeds(f)) == e.kernel);
        IntegratorSettings generic;
        generic.forceGeneric = true;
        CHECK(pathKernel(f, generic) == kCompiledKernelFeatures);
        CHECK(pathKernel(f, IntegratorSettings{}) == kernelNeeds(f));
    }
    CHECK(kernelName(kGenericKernel) == "generic");
}

TEST_CASE("features: OBJ files with and without normals, texture coordinates and emitters") {
    test::ScratchDir dir;
    dir.write("m.mtl",
              "newmtl lamp\nKd 0 0 0\nKe 4 4 4\n"
              "newmtl shiny\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 50\n"
              "newmtl glass\nillum 7\nNi 1.5\n"
              "newmtl unused\nillum 5\nKs 1 1 1\n");
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nvt 1 0\nvt 1 1\n";
    struct Case {
        const char* name;
        std::string faces;
        bool smooth;
        const char* bsdfs;
        const char* lights;
    };
    const Case cases[] = {
        {"flat, no materials", "f 1 2 3\nf 1 3 4\n", false, "diffuse", "none"},
        {"texture coordinates only", "f 1/1 2/2 3/3\n", false, "diffuse", "none"},
        {"normals on every corner", "f 1//1 2//1 3//1\nf 1 3 4\n", true, "diffuse", "none"},
        {"emitter", "mtllib m.mtl\nusemtl lamp\nf 1 2 3\nusemtl shiny\nf 1 3 4\n", false, "diffuse, glossy",
         "area triangles"},
        {"glass, with normals and texture coordinates", "mtllib m.mtl\nusemtl glass\nf 1/1/1 2/2/1 3/3/1\n", true,
         "dielectric", "none"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.name);
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", quad + c.faces), s, warnings);
        const Features f = featuresOf(s);
        CHECK(f.smoothNormals == c.smooth);
        CHECK(bsdfKindsText(f) == c.bsdfs);  // the unused mirror material does not count
        CHECK(lightKindsText(f) == c.lights);
        CHECK(f.spheres == 0);
        // Flat meshes store no normals and no normal indices; smooth ones one set per triangle.
        CHECK(s.normals.empty() == !c.smooth);
        CHECK(s.triangleNormals.size() == (c.smooth ? s.triangles.size() : 0));
        CHECK(mentions(storageOmissions(f), "per-vertex normals") == !c.smooth);
        CHECK(mentions(storageOmissions(f), "texture coordinates"));
        CHECK(mentions(storageOmissions(f), "sphere arrays"));
    }
}

TEST_CASE("features: a smooth triangle after flat ones keeps the flat ones flat") {
    Scene s;
    s.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    s.normals = {packNormal(Vec3(0, 0, 1))};
    s.addMaterial(Material{});
    s.addTriangle(Triangle{{0, 1, 2}});
    CHECK(!s.smoothShaded());
    CHECK(s.addTriangle(Triangle{{0, 1, 2}}, NormalIndices{0, 0, 0}));
    REQUIRE(s.triangleNormals.size() == 2);
    CHECK(s.normalIndices(0) == kFlatNormals);
    CHECK(s.normalIndices(1) == NormalIndices{0, 0, 0});
}

// An octahedron with one normal per vertex (the direction of the vertex), lit by the
// background and a point light, seen from -z: every triangle smooth.
Scene smoothOctahedron(const test::ScratchDir& dir, const std::string& faces) {
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("octahedron.obj", "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
                                        "vn 1 0 0\nvn -1 0 0\nvn 0 1 0\nvn 0 -1 0\nvn 0 0 1\nvn 0 0 -1\n" + faces),
            s, warnings);
    s.background = Spectrum(0.5f);
    s.pointLights.push_back({Vec3(2.0f, 2.0f, -3.0f), Spectrum(10.0f)});
    s.camera.eye = Vec3(0.3f, 0.4f, -4.0f);
    s.camera.width = s.camera.height = 24;
    return s;
}

TEST_CASE("normals indexed by vertex: the same film in fewer bytes, only where each vertex has one normal") {
    test::ScratchDir dir;
    const std::string perVertex = "f 1//1 3//3 5//5\nf 3//3 2//2 5//5\nf 2//2 4//4 5//5\nf 4//4 1//1 5//5\n"
                                  "f 3//3 1//1 6//6\nf 2//2 3//3 6//6\nf 4//4 2//2 6//6\nf 1//1 4//4 6//6\n";
    // Smooth only, and with a flat triangle of its own vertices beside it.
    const std::string flatBeside = "v 1 1 0.5\nv 2 1 0.5\nv 1 2 0.5\nf 7 8 9\n";
    for (const std::string& faces : {perVertex, perVertex + flatBeside}) {
        CAPTURE(faces);
        const Scene corners = smoothOctahedron(dir, faces);
        Scene byVertex = corners;
        byVertex.indexNormalsByVertex();
        CHECK(byVertex.normalsByVertex);
        CHECK(byVertex.triangleNormals.empty());
        CHECK(byVertex.smoothShaded());
        CHECK(sceneBytes(byVertex).normals < sceneBytes(corners).normals);
        CHECK(mentions(storageOmissions(featuresOf(byVertex)), "per-triangle normal indices"));
        CHECK(!mentions(storageOmissions(featuresOf(corners)), "per-triangle normal indices"));
        for (size_t t = 0; t < corners.triangles.size(); ++t) {
            const NormalIndices& was = corners.normalIndices(t);
            const NormalIndices& now = byVertex.normalIndices(t);
            CHECK((was == kFlatNormals) == (now == kFlatNormals));
            if (was != kFlatNormals)
                for (size_t j = 0; j < 3; ++j) CHECK(byVertex.normals[now[j]] == corners.normals[was[j]]);
        }
        test::RenderJob job;
        job.spp = 4;
        const test::Rendered a = test::renderScene(corners, job), b = test::renderScene(byVertex, job);
        CHECK(a.film.rawSums() == b.film.rawSums());
        CHECK(*std::max_element(a.film.rawSums().begin(), a.film.rawSums().end()) > 0);  // lit, not black
    }

    // The top vertex (5) with the normal of vertex 1 in one face: two normals, so the
    // corners keep their indices; so do they beside a flat face.
    for (const std::string& faces : {"f 1//1 3//3 5//1\n" + perVertex, "f 1 3 5\n" + perVertex}) {
        Scene mixed = smoothOctahedron(dir, faces);
        const std::vector<NormalIndices> before = mixed.triangleNormals;
        mixed.indexNormalsByVertex();
        CHECK(!mixed.normalsByVertex);
        CHECK(mixed.triangleNormals == before);
    }
}

TEST_CASE("features: GGX lobes need the microfacet kernel; smooth scenes leave it out and say so") {
    // cornell-sun with one of its materials made rough, then metallic-roughness.
    const Features smooth = featuresOf(builtin("cornell-sun"));
    CHECK(!smooth.microfacet);
    CHECK(mentions(kernelOmissions(kernelNeeds(smooth)), "GGX microfacet lobes"));
    Scene rough = builtin("cornell-sun");
    for (Material& m : rough.materials)
        if (!isBlack(m.km) && !(m.ior > 0.0f)) m.roughness = 0.3f;  // the mirror
    const Features roughF = featuresOf(rough);
    CHECK(roughF.microfacet);
    CHECK(bsdfKindsText(roughF) == "diffuse, glossy, mirror, dielectric, microfacet");
    CHECK(kernelNeeds(roughF) == (kKernelFullBsdf | kKernelDeltaOrBackground | kKernelMicrofacet));
    CHECK(kernelName(kernelNeeds(roughF)) == "one-light");
    CHECK(!mentions(kernelOmissions(kernelNeeds(roughF)), "GGX"));
    // A metallic-roughness material alone needs the full Bsdf under the GGX lobes, not
    // DiffuseBsdf: a diffuse scene's kernel would have neither.
    Scene cornell = builtin("cornell");
    for (Material& m : cornell.materials)
        if (!m.emits()) m.metallic = 0.0f;
    const Features pbr = featuresOf(cornell);
    CHECK(kernelName(kernelNeeds(pbr)) == "area-lights");
    CHECK(kernelName(kernelNeeds(featuresOf(builtin("cornell")))) == "diffuse+area-lights");
    // A metal's kd is no diffuse lobe (the lamp's kd included).
    for (Material& m : cornell.materials) m.metallic = 1.0f;
    CHECK(bsdfKindsText(featuresOf(cornell)) == "microfacet");
    // Masks: the microfacet bit only with the full BSDF.
    CHECK(isKernel(kKernelFullBsdf | kKernelMicrofacet));
    CHECK(!isKernel(kKernelMicrofacet));
    CHECK(isKernel(kCompiledKernelFeatures));
}

TEST_CASE("explain: names what cornell and cornell-sun leave out") {
    const Features cornell = featuresOf(builtin("cornell"));
    std::vector<Omission> omitted = storageOmissions(cornell);
    for (const Omission& o : kernelOmissions(kernelNeeds(cornell))) omitted.push_back(o);
    const std::string text = explainText(cornell, "pt-mis", kernelName(kernelNeeds(cornell)), omitted);
    CHECK(text.find("kernel: diffuse+area-lights") != std::string::npos);
    CHECK(text.find("Phong, mirror and glass lobes") != std::string::npos);
    CHECK(text.find("point, directional and background light paths") != std::string::npos);
    CHECK(text.find("sphere arrays") != std::string::npos);
    CHECK(text.find("per-vertex normals") != std::string::npos);
    // Two lights chosen by power: the table and the choice stay.
    CHECK(text.find("light-selection table") == std::string::npos);
    CHECK(text.find("light selection: power\n") != std::string::npos);
    // Thousands of lights: the light tree.
    const Features hall = featuresOf(builtin("many-lights"));
    const std::string hallText = explainText(hall, "pt-mis", kernelName(kernelNeeds(hall)), storageOmissions(hall));
    CHECK(hallText.find("light selection: tree (light tree of ") != std::string::npos);
    CHECK(hallText.find("lights are chosen by the light tree") != std::string::npos);
    CHECK(text.find("light selection per shadow ray") == std::string::npos);

    const Features sun = featuresOf(builtin("cornell-sun"));
    const std::vector<Omission> sunKernel = kernelOmissions(kernelNeeds(sun));
    CHECK(mentions(sunKernel, "light selection per shadow ray"));
    CHECK(!mentions(sunKernel, "Phong"));
    CHECK(!mentions(sunKernel, "point, directional"));
    CHECK(mentions(storageOmissions(sun), "light-selection table"));
    CHECK(!mentions(storageOmissions(sun), "sphere arrays"));
}

TEST_CASE("explain: a method that samples no lights says what that leaves out") {
    REQUIRE(findIntegrator("pt-bsdf"));
    CHECK(!findIntegrator("pt-bsdf")->samplesLights);
    CHECK(findIntegrator("pt-mis")->samplesLights);
    CHECK(findIntegrator("nope") == nullptr);
    const std::vector<Omission> point = lightSamplingOmissions("pt-bsdf", featuresOf(builtin("cornell-point")));
    CHECK(mentions(point, "light sampling"));
    CHECK(mentions(point, "point and directional lights"));
    CHECK(!mentions(lightSamplingOmissions("pt-bsdf", featuresOf(builtin("cornell"))), "point and directional"));
}

TEST_CASE("kernels: pt-bsdf's image does not depend on the light selection it never uses") {
    // render builds its light set without a selection table for such a method.
    Scene scene = builtin("cornell-area-spheres");
    scene.camera.width = scene.camera.height = 16;
    test::RenderJob job;
    job.integrator = "pt-bsdf";
    job.spp = 4;
    const test::Rendered byPower = test::renderScene(scene, job);
    job.lightSelection = LightSelection::Uniform;
    CHECK(test::renderScene(scene, job).film.rawSums() == byPower.film.rawSums());
}

TEST_CASE("kernels: specialised and generic give bit-identical films on every built-in scene") {
    for (const BuiltinSceneInfo& info : builtinScenes()) {
        Scene scene = builtin(info.name);
        scene.camera.width = scene.camera.height = 20;
        for (const char* method : {"pt-mis", "pt-nee", "pt-bsdf"}) {
            CAPTURE(info.name);
            CAPTURE(method);
            test::RenderJob job;
            job.integrator = method;
            job.spp = 4;
            const test::Rendered specialised = test::renderScene(scene, job);
            job.integratorSettings.forceGeneric = true;
            const test::Rendered generic = test::renderScene(scene, job);
            CHECK(specialised.film.rawSums() == generic.film.rawSums());
            CHECK(specialised.stats.rays == generic.stats.rays);
        }
    }
}

}  // namespace rt
