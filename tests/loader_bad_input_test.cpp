// The malformed-input corpus (tests/bad/): every file must fail with its own one-line
// message naming the file and, where there is one, the line. Plus what cannot be
// committed: missing files, directories, a million-vertex face.
#include <doctest/doctest.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "render/film_file.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scratch_dir.h"

namespace rt {
namespace {

namespace fs = std::filesystem;

// Relative to the repository root, where the tests run.
const fs::path kCorpus = fs::path(__FILE__).parent_path() / "bad";

// File -> what its error message must contain. The .mtl files are reached through
// the .obj file of the same name; .film files are read as --resume and merge read them.
const std::map<std::string, std::string> kExpected = {
    // OBJ numbers
    {"nan-vertex.obj", "nan-vertex.obj:2: non-finite coordinate 'nan'"},
    {"inf-vertex.obj", "inf-vertex.obj:3: non-finite coordinate 'inf'"},
    {"neg-inf-normal.obj", "neg-inf-normal.obj:4: non-finite coordinate '-inf'"},
    {"huge-vertex.obj", "huge-vertex.obj:1: coordinate '1e39' overflows float"},
    {"huge-double.obj", "huge-double.obj:2: coordinate '1e400' overflows float"},
    {"garbage-number.obj", "garbage-number.obj:2: bad number 'abc'"},
    {"hex-number.obj", "hex-number.obj:1: bad number '0x1p3'"},
    {"comma-decimal.obj", "comma-decimal.obj:2: bad number '0,5'"},
    {"missing-coordinate.obj", "missing-coordinate.obj:2: v takes x y z, x y z w, or x y z r g b, got 2 numbers"},
    {"too-many-coordinates.obj", "too-many-coordinates.obj:1: v takes x y z, x y z w, or x y z r g b, got 5"},
    {"vn-two-numbers.obj", "vn-two-numbers.obj:4: vn takes x y z, got 2 numbers"},
    {"vt-nan.obj", "vt-nan.obj:4: non-finite coordinate 'nan'"},
    {"vt-garbage.obj", "vt-garbage.obj:4: bad number 'x'"},
    {"truncated-vertex.obj", "truncated-vertex.obj:5: v takes x y z"},
    {"truncated-exponent.obj", "truncated-exponent.obj:3: bad number '3e'"},
    // OBJ indices
    {"index-zero.obj", "index-zero.obj:4: index 0 in '0' (OBJ indices start at 1)"},
    {"index-out-of-range.obj", "index-out-of-range.obj:5: vertex index 9 out of range (the file has 3)"},
    {"negative-out-of-range.obj", "negative-out-of-range.obj:4: vertex index -4 out of range (3 defined before"},
    {"negative-before-vertices.obj", "negative-before-vertices.obj:1: vertex index -1 out of range (0 defined"},
    {"normal-index-out-of-range.obj", "normal-index-out-of-range.obj:5: normal index 2 out of range (the file has 1)"},
    {"texcoord-index-zero.obj", "texcoord-index-zero.obj:5: index 0 in '2/0'"},
    {"texcoord-without-texcoords.obj", "texcoord-without-texcoords.obj:4: texture coordinate index 1 out of range"},
    {"bad-index-syntax.obj", "bad-index-syntax.obj:4: bad index '1/'"},
    {"float-index.obj", "float-index.obj:4: bad index '1.5'"},
    {"four-part-index.obj", "four-part-index.obj:4: bad index '1/1/1/1'"},
    {"huge-index.obj", "huge-index.obj:4: bad index '99999999999999999999'"},
    {"face-two-vertices.obj", "face-two-vertices.obj:4: a face needs at least 3 vertices, this has 2"},
    {"line-zero-index.obj", "line-zero-index.obj:4: index 0 in '0'"},
    {"trailing-comment-in-face.obj", "trailing-comment-in-face.obj:4: a comment must be on a line of its own"},
    // OBJ files
    {"empty.obj", "empty.obj: no faces"},
    {"no-faces.obj", "no-faces.obj: no faces"},
    {"only-comments.obj", "only-comments.obj: no faces"},
    {"binary-garbage.obj", "binary-garbage.obj: not a text OBJ file"},
    {"png-renamed.obj", "png-renamed.obj: not a text OBJ file"},
    {"utf16.obj", "utf16.obj: not a text OBJ file"},
    // MTL
    {"mtl-nan.obj", "mtl-nan.mtl:2: non-finite number 'nan'"},
    {"mtl-negative.obj", "mtl-negative.mtl:3: negative Ks"},
    {"mtl-two-numbers.obj", "mtl-two-numbers.mtl:3: Kd needs 3 numbers (R G B) or 1 (grey)"},
    {"mtl-missing-number.obj", "mtl-missing-number.mtl:2: missing number"},
    {"mtl-illum.obj", "mtl-illum.mtl:2: bad integer '1.5'"},
    {"mtl-spectral.obj", "mtl-spectral.mtl:2: Kd spectral is not supported"},
    {"mtl-huge.obj", "mtl-huge.mtl:3: number '1e39' overflows float"},
    {"mtl-binary.obj", "mtl-binary.mtl: not a text MTL file"},
    {"mtl-pr-word.obj", "mtl-pr-word.mtl:3: bad number 'rough'"},
    {"mtl-pm-two.obj", "mtl-pm-two.mtl:3: unexpected '0.5'"},
    // scene files
    {"unknown-keyword.scene", "unknown-keyword.scene:3: unknown keyword 'sphre'"},
    {"missing-number.scene", "missing-number.scene:2: missing number (usage: sphere CX CY CZ RADIUS MATERIAL)"},
    {"bad-number.scene", "bad-number.scene:2: bad number 'abc'"},
    {"nan-number.scene", "nan-number.scene:3: non-finite number 'nan'"},
    {"inf-number.scene", "inf-number.scene:3: non-finite number '-inf'"},
    {"huge-number.scene", "huge-number.scene:2: number '1e39' overflows float"},
    {"unknown-material.scene", "unknown-material.scene:2: unknown material 'blue'"},
    {"material-redefined.scene", "material-redefined.scene:3: material 'white' redefined (first on line 1)"},
    {"negative-radius.scene", "negative-radius.scene:2: sphere radius must be > 0, not -1"},
    {"energy.scene", "energy.scene:1: kd+ks+km = 1.2 > 1"},
    {"roughness-range.scene", "roughness-range.scene:1: roughness must be in [0, 1]"},
    {"metallic-range.scene", "metallic-range.scene:1: metallic must be in [0, 1]"},
    {"roughness-alone.scene", "roughness-alone.scene:1: roughness needs km, ior or metallic"},
    {"metallic-with-ks.scene", "metallic-with-ks.scene:1: metallic makes kd the base colour"},
    {"material-unknown-option.scene", "material-unknown-option.scene:1: unknown material option 'shiny'"},
    {"negative-colour.scene", "negative-colour.scene:1: negative kd"},
    {"two-number-colour.scene", "two-number-colour.scene:1: a colour is 3 numbers (R G B) or 1 (grey), not 2"},
    {"zero-ior.scene", "zero-ior.scene:1: ior must be > 0"},
    {"mesh-missing.scene", "mesh-missing.scene:1: cannot read mesh 'nothere.obj': no such file"},
    {"mesh-directory.scene", "mesh-directory.scene:1: mesh '.' is a directory"},
    {"mesh-bad-inner.scene", "nan-vertex.obj:2: non-finite coordinate 'nan'"},
    {"mesh-bad-scale.scene", "mesh-bad-scale.scene:1: scale must be > 0"},
    {"mesh-unknown-option.scene", "mesh-unknown-option.scene:1: unknown mesh option 'size'"},
    {"mesh-unknown-material.scene", "mesh-unknown-material.scene:1: unknown material 'gold'"},
    {"instance-missing.scene", "instance-missing.scene:2: cannot read mesh 'nothere.obj': no such file"},
    {"instance-bad-inner.scene", "nan-vertex.obj:2: non-finite coordinate 'nan'"},
    {"instance-bad-number.scene", "instance-bad-number.scene:2: bad number 'two'"},
    {"instance-scale-zero.scene", "instance-scale-zero.scene:1: scale must not be 0 (the transform would be singular)"},
    {"instance-singular.scene", "instance-singular.scene:1: the instance transform overflows float"},
    {"instance-zero-axis.scene", "instance-zero-axis.scene:1: rotation axis is zero"},
    {"instance-unknown-option.scene", "instance-unknown-option.scene:1: unknown instance option 'mirror'"},
    {"empty.scene", "empty.scene: empty scene file"},
    {"comments-only.scene", "comments-only.scene: empty scene file"},
    {"no-geometry.scene", "no-geometry.scene: no geometry"},
    {"film-too-large.scene", "film-too-large.scene:1: film size must be 1 to 16384, not 20000"},
    {"film-zero.scene", "film-zero.scene:1: film size must be 1 to 16384, not 0"},
    {"film-fraction.scene", "film-fraction.scene:1: bad integer '512.5'"},
    {"fov-180.scene", "fov-180.scene:1: fov must be between 0 and 180 degrees, not 180"},
    {"camera-eye-is-target.scene", "camera-eye-is-target.scene:1: target equals eye"},
    {"camera-up-parallel.scene", "camera-up-parallel.scene:1: up is parallel to the view direction"},
    {"camera-duplicate-option.scene", "camera-duplicate-option.scene:1: duplicate option 'eye'"},
    {"camera-twice.scene", "camera-twice.scene:2: camera redefined (first on line 1)"},
    {"camera-without-target.scene", "camera-without-target.scene:1: missing target X Y Z (or forward X Y Z)"},
    {"unexpected-token.scene", "unexpected-token.scene:1: unexpected '0' (usage: background R G B)"},
    {"directional-zero.scene", "directional-zero.scene:1: light direction is zero"},
    {"point-light-keyword.scene", "point-light-keyword.scene:1: expected 'intensity', not 'power'"},
    {"truncated.scene", "truncated.scene:3: missing number (usage: camera eye"},
    {"binary.scene", "binary.scene: not a text scene file"},
    // glTF (tinygltf's own messages where it finds the problem)
    {"gltf-accessor-out-of-range.gltf",
     "gltf-accessor-out-of-range.gltf: meshes[0].primitives[0].POSITION: accessor 4 out of range (the file has 1)"},
    {"gltf-accessor-past-view.gltf",
     "gltf-accessor-past-view.gltf: meshes[0].primitives[0].POSITION: accessors[0]: 4 elements from byteOffset 0 run "
     "past the end of bufferViews[0] (36 bytes)"},
    {"gltf-bad-json.gltf", "gltf-bad-json.gltf: tinygltf: [json.exception.parse_error.101] parse error at line 1"},
    {"gltf-bad-stride.gltf", "gltf-bad-stride.gltf: meshes[0].primitives[0].POSITION: accessors[0]: bufferViews[0]: "
                             "byteStride 4 must be from the element's size (12) to 252"},
    {"gltf-base-colour-range.gltf", "gltf-base-colour-range.gltf: materials[0]: baseColorFactor: 2 is outside [0, 1]"},
    {"gltf-index-out-of-range.gltf", "gltf-index-out-of-range.gltf: meshes[0].primitives[0].indices: accessors[1]: "
                                     "index 5 (element 2) out of range (3 vertices)"},
    {"gltf-missing-buffer.gltf", "gltf-missing-buffer.gltf: tinygltf: File not found : gltf-nothere.bin"},
    {"gltf-nan-position.gltf",
     "gltf-nan-position.gltf: meshes[0].primitives[0].POSITION: accessors[0]: element 1 is not finite"},
    {"gltf-no-position.gltf", "gltf-no-position.gltf: meshes[0].primitives[0]: no POSITION attribute"},
    {"gltf-node-cycle.gltf", "gltf-node-cycle.gltf: scenes[0].nodes: node 0 is a child of nodes[1], not a root"},
    {"gltf-not-glb.glb", "gltf-not-glb.glb: tinygltf: Invalid magic."},
    {"gltf-position-int.gltf", "gltf-position-int.gltf: meshes[0].primitives[0].POSITION: accessors[0]: component "
                               "type UNSIGNED_INT is not allowed here"},
    {"gltf-required-extension.gltf",
     "gltf-required-extension.gltf: requires extension KHR_draco_mesh_compression, which is not supported"},
    {"gltf-truncated.glb", "gltf-truncated.glb: tinygltf: Invalid glTF binary."},
    {"gltf-view-past-buffer.gltf", "gltf-view-past-buffer.gltf: meshes[0].primitives[0].POSITION: accessors[0]: "
                                   "bufferViews[0]: byteOffset 8 + byteLength 36 is past the end of its buffer"},
    // film files: what fuzzing (tests/fuzz/) and review found in readFilmFile
    {"film-fingerprint-not-hex.film", "film-fingerprint-not-hex.film: bad fingerprint line"},
    {"film-size-huge.film", "film-size-huge.film: truncated or oversized film data"},
    {"film-samples-odd.film", "film-samples-odd.film: bad sample range"},
};

// The message of the InputError that loading path throws; fails the test if none.
std::string errorOf(const std::string& path) {
    std::vector<std::string> warnings;
    FilmInfo info;
    try {
        if (fs::path(path).extension() == ".film") readFilmFile(path, info);
        else loadScene(path, warnings);
    } catch (const InputError& e) {
        return e.what();
    }
    FAIL("no error loading " << path);
    return {};
}

void checkError(const std::string& path, const std::string& expected) {
    const std::string message = errorOf(path);
    CAPTURE(path);
    CHECK(message.find(expected) != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
    CHECK_MESSAGE(message.find('\r') == std::string::npos, message);
}

}  // namespace

TEST_CASE("bad input: every corpus file fails with its message and line") {
    REQUIRE_MESSAGE(fs::is_directory(kCorpus), kCorpus << " not found: run the tests from the repository root");
    size_t checked = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(kCorpus)) {
        const std::string name = entry.path().filename().string();
        if (entry.path().extension() == ".mtl") continue;
        const auto it = kExpected.find(name);
        CHECK_MESSAGE(it != kExpected.end(), name << " has no expected message in kExpected");
        if (it == kExpected.end()) continue;
        checkError(entry.path().string(), it->second);
        ++checked;
    }
    CHECK(checked == kExpected.size());  // and no entry lacks its file
}

TEST_CASE("bad input: missing files, directories and unknown names") {
    test::ScratchDir dir;
    checkError(dir.file("nothere.obj"), "nothere.obj: no such file");
    checkError(dir.file("nothere.scene"), "nothere.scene: no such file");
    checkError(dir.file("nothere.gltf"), "nothere.gltf: no such file");
    fs::create_directory(dir.file("folder.glb"));
    checkError(dir.file("folder.glb"), "folder.glb: is a directory, not a file");
    fs::create_directory(dir.file("folder.obj"));
    fs::create_directory(dir.file("folder.scene"));
    checkError(dir.file("folder.obj"), "folder.obj: is a directory, not a file");
    checkError(dir.file("folder.scene"), "folder.scene: is a directory, not a file");
    fs::create_directory(dir.file("plain-folder"));
    checkError(dir.file("plain-folder"), "plain-folder: is a directory, not a scene file");
    checkError("definitely-not-a-scene", "unknown scene 'definitely-not-a-scene' (see --list-scenes)");
    // A mesh that names a library which is a directory.
    fs::create_directory(dir.file("lib.mtl"));
    checkError(dir.write("dirlib.obj", "mtllib lib.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
               "lib.mtl: is a directory, not a file");
}

TEST_CASE("bad input: a million-vertex face loads when convex; a huge concave one is refused") {
    test::ScratchDir dir;
    for (const bool concave : {false, true}) {
        // 200000 is far over the ear-clipping limit yet keeps the test quick.
        const int n = concave ? 200000 : 1000000;
        std::string text = "# generated\n";
        text.reserve(size_t(n) * 48);
        std::string face = "f";
        char number[32];
        const auto append = [&](std::string& out, auto x) {
            out.append(number, size_t(std::to_chars(number, number + sizeof number, x).ptr - number));
        };
        for (int i = 0; i < n; ++i) {
            const double a = 2.0 * double(kPi) * i / n;
            const double r = (concave && i % 2) ? 0.5 : 1.0;
            text += "v ";
            append(text, r * std::cos(a));
            text += ' ';
            append(text, r * std::sin(a));
            text += " 0\n";
            face += " -";  // each vertex counted back from the face line
            append(face, n - i);
        }
        text += face + "\n";
        const std::string path = dir.write(concave ? "star.obj" : "disc.obj", text);
        CAPTURE(concave);
        if (concave) {
            checkError(path, "star.obj:200002: a face of 200000 vertices must be convex");
        } else {
            std::vector<std::string> warnings;
            const Scene s = loadScene(path, warnings);
            CHECK(s.triangles.size() + s.degenerateSkipped == size_t(n - 2));
        }
    }
}

}  // namespace rt
