// Image textures: decoding (formats, sRGB, orientation, damaged files), the mip pyramid
// and its lookups, the OBJ/MTL loading (one image per file, uvs only where textured,
// missing maps), and renders against analytic answers: a distant checkerboard renders
// to its mean, a cut-out board's shadow is exactly its pattern, and next-event estimation
// and BSDF sampling agree per pixel through cut-outs and on a textured emitter.
#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

#include "image_encode.h"
#include "image_ztest.h"
#include "placed_scene.h"
#include "integrator/kernel.h"
#include "render_harness.h"
#include "scene/features.h"
#include "scene/input_error.h"
#include "scene/load.h"
#include "scene/obj_loader.h"
#include "scene/scene_fingerprint.h"
#include "scene/texture_file.h"
#include "scene/texture_shading.h"
#include "scratch_dir.h"

using namespace rt;
using test::encode;

namespace {

// A checkerboard of n x n texels in cells of `cell` texels, grey: 255 where the cell's
// column + row is odd, row 0 the top.
std::vector<unsigned char> checker(int n, int cell = 1) {
    std::vector<unsigned char> t(size_t(n) * n);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) t[size_t(y) * n + x] = (x / cell + y / cell) % 2 ? 255 : 0;
    return t;
}

void checkNear(const Spectrum& a, const Spectrum& b, float tolerance = 1e-5f) {
    CAPTURE(a.x);
    CAPTURE(a.y);
    CAPTURE(a.z);
    CAPTURE(b.x);
    CAPTURE(b.y);
    CAPTURE(b.z);
    CHECK(std::fabs(a.x - b.x) <= tolerance);
    CHECK(std::fabs(a.y - b.y) <= tolerance);
    CHECK(std::fabs(a.z - b.z) <= tolerance);
}

std::string loadError(const std::string& path, TextureUse use = TextureUse::Colour) {
    try {
        loadTexture(path, use);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("texture: the mip pyramid box-filters down to the mean") {
    // 8 x 4, one channel: levels 8x4, 4x2, 2x1, 1x1; each texel the mean of its 2 x 2 (or 2 x 1).
    std::vector<float> v;
    for (int i = 0; i < 32; ++i) v.push_back(float(i * i % 7));
    double mean = 0.0;
    for (float x : v) mean += x / 32.0;
    const Texture t("t", TextureUse::Data, 8, 4, 1, v);
    REQUIRE(t.levelCount() == 4);
    CHECK(t.texel(1, 1, 0).x == doctest::Approx((v[2] + v[3] + v[10] + v[11]) / 4.0f));
    CHECK(t.texel(3, 0, 0).x == doctest::Approx(mean));
    CHECK(t.mean().x == doctest::Approx(mean));
    // Odd sides fold the leftover row and column into the last texel: 5 x 3 -> 2 x 1 -> 1 x 1.
    const Texture odd("o", TextureUse::Data, 5, 3, 1, std::vector<float>(15, 0.25f));
    CHECK(odd.levelCount() == 3);
    CHECK(odd.mean().x == doctest::Approx(0.25f));
    // A footprint of the image's longer side (or more) reads the mean; none reads texels.
    CHECK(t.lookup(Vec2(0.3f, 0.6f), 8.0f / std::sqrt(32.0f), false).x == doctest::Approx(mean));
    CHECK(t.lookup(Vec2(0.3f, 0.6f), 100.0f, false).x == doctest::Approx(mean));
    CHECK(t.lookup(Vec2(1.5f / 8.0f, 1.0f - 0.5f / 4.0f), 0.0f, false).x == v[1]);
}

TEST_CASE("texture: v = 0 is the image's bottom row; repeat and -clamp addressing") {
    test::ScratchDir dir;
    // 2 x 2: top row red, green; bottom row blue, white.
    const std::vector<unsigned char> rgb{255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    const Texture t = loadTexture(dir.write("q.png", encode("png", 2, 2, 3, rgb)), TextureUse::Colour);
    const Spectrum red(1, 0, 0), green(0, 1, 0), blue(0, 0, 1), white(1.0f);
    checkNear(t.lookup(Vec2(0.25f, 0.25f), 0.0f, false), blue);   // bottom left
    checkNear(t.lookup(Vec2(0.75f, 0.75f), 0.0f, false), green);  // top right
    checkNear(t.lookup(Vec2(0.25f, 0.75f), 0.0f, false), red);
    checkNear(t.lookup(Vec2(1.25f, -0.75f), 0.0f, false), blue);  // repeats
    checkNear(t.lookup(Vec2(-3.75f, 2.25f), 0.0f, false), blue);
    checkNear(t.lookup(Vec2(0.5f, 0.25f), 0.0f, false), 0.5f * (blue + white));  // bilinear between centres
    // Repeat wraps across the edge (u = 0: halfway to the other side), clamp does not.
    checkNear(t.lookup(Vec2(0.0f, 0.25f), 0.0f, false), 0.5f * (blue + white));
    checkNear(t.lookup(Vec2(0.0f, 0.25f), 0.0f, true), blue);
    checkNear(t.lookup(Vec2(7.0f, 0.25f), 0.0f, true), white);
}

TEST_CASE("texture: 8-bit colour is sRGB decoded to linear, alpha and data are linear") {
    test::ScratchDir dir;
    // grey 128 with alpha 64, and grey 255 with alpha 255.
    const std::string path = dir.write("ga.png", encode("png", 2, 1, 2, {128, 64, 255, 255}));
    const float srgb128 = float(std::pow((128.0 / 255.0 + 0.055) / 1.055, 2.4));
    checkNear(loadTexture(path, TextureUse::Colour).texel(0, 0, 0), Spectrum(srgb128));
    CHECK(loadTexture(path, TextureUse::Alpha).texel(0, 0, 0).x == doctest::Approx(64.0 / 255.0));
    CHECK(loadTexture(path, TextureUse::Data).texel(0, 0, 0).x == doctest::Approx(128.0 / 255.0));
    // Without an alpha channel, map_d reads the first one.
    const std::string rgb = dir.write("rgb.png", encode("png", 1, 1, 3, {51, 200, 7}));
    CHECK(loadTexture(rgb, TextureUse::Alpha).texel(0, 0, 0).x == doctest::Approx(51.0 / 255.0));
    CHECK(srgb128 == doctest::Approx(0.2158605));
}

TEST_CASE("texture files: PNG, JPEG, TGA, BMP, HDR and PFM") {
    test::ScratchDir dir;
    // 3 x 2, rows top to bottom: dark then light, so orientation shows.
    const std::vector<unsigned char> rgb{10, 10, 10, 10, 10, 10, 10, 10, 10, 240, 240, 240, 240, 240, 240, 240, 240, 240};
    for (const char* ext : {"png", "jpg", "tga", "bmp"}) {
        CAPTURE(ext);
        const Texture t = loadTexture(dir.write(std::string("i.") + ext, encode(ext, 3, 2, 3, rgb)), TextureUse::Data);
        CHECK(t.width() == 3);
        CHECK(t.height() == 2);
        CHECK(t.texel(0, 1, 0).x == doctest::Approx(10.0 / 255.0).epsilon(0.1));
        CHECK(t.texel(0, 1, 1).x == doctest::Approx(240.0 / 255.0).epsilon(0.02));
    }
    // Float formats are linear as they stand: stb's HDR writer, and a PFM (rows bottom first).
    const std::vector<float> hdr{0.5f, 1.0f, 2.0f, 4.0f, 8.0f, 16.0f};
    const Texture h = loadTexture(dir.write("i.hdr", test::encodeHdr(1, 2, 3, hdr)), TextureUse::Colour);
    checkNear(h.texel(0, 0, 1), Spectrum(4, 8, 16), 0.1f);
    std::string pfm = "Pf\n1 2\n-1\n";
    const float rows[2] = {3.0f, 0.25f};  // bottom row, then top
    pfm.append(reinterpret_cast<const char*>(rows), sizeof rows);
    const Texture p = loadTexture(dir.write("i.pfm", pfm), TextureUse::Data);
    CHECK(p.texel(0, 0, 0).x == 0.25f);
    CHECK(p.texel(0, 0, 1).x == 3.0f);
}

TEST_CASE("texture files: damaged, truncated and huge ones are errors, never crashes") {
    test::ScratchDir dir;
    const std::string png = encode("png", 4, 4, 3, std::vector<unsigned char>(48, 99));
    const std::string bmp = encode("bmp", 4, 4, 3, std::vector<unsigned char>(48, 99));
    const std::string garbage = dir.write("garbage.png", "this is not an image at all");
    CHECK(loadError(garbage) == garbage + ": not a PNG, JPEG, TGA or BMP image, or a damaged one (unknown image type)");
    CHECK(loadError(dir.write("empty.png", "")).find("empty.png: not a PNG") != std::string::npos);
    const std::string hdrAsPng = dir.write("radiance.png", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\n\x80\x80\x80\x81");
    CHECK(loadError(hdrAsPng) == hdrAsPng + ": a Radiance HDR image under another extension (name it .hdr)");
    // An empty IDAT chunk ahead of the data is legal and decodes as without it (stb hands
    // memcpy a null buffer there; make fuzz found it under UBSan: Makefile, stb_image.o).
    // A chunk whose length runs past the end (stb would first grow its buffer to it).
    std::string longChunk = png;
    longChunk.replace(png.find("IDAT") - 4, 4, std::string("\x3f\xff\xff\xf0", 4));
    CHECK(loadError(dir.write("long-chunk.png", longChunk)).find("runs past the end of the file") != std::string::npos);
    // A JPEG Huffman table of more than 256 symbols (stb would write past its table; make
    // fuzz found it under UBSan), ahead of a valid image's own tables and after its scan.
    const std::string jpg = encode("jpg", 4, 4, 3, std::vector<unsigned char>(48, 99));
    std::string wideTable("\xff\xc4\x00\x13\x00", 5);
    wideTable.append(16, '\x11');
    for (const size_t at : {size_t(2), jpg.size() - 2}) {
        std::string bad = jpg;
        bad.insert(at, wideTable);
        CHECK(loadError(dir.write("wide-table.jpg", bad)) ==
              dir.file("wide-table.jpg") + ": a JPEG Huffman table codes 272 symbols (at most 256): damaged file");
    }
    CHECK(loadError(dir.write("fuzz.jpg", std::string("\xff\xff\xd8\xff\xc4\xff", 6) + std::string(13, '\0') +
                                              "\xfe\xff\xfd"))
              .find("a JPEG Huffman table codes") != std::string::npos);
    std::string emptyIdat = png;
    emptyIdat.insert(png.find("IDAT") - 4, std::string("\0\0\0\0IDAT\x35\xaf\x06\x1e", 12));
    CHECK(loadTexture(dir.write("empty-idat.png", emptyIdat), TextureUse::Data).texel(0, 3, 3).x ==
          loadTexture(dir.write("plain.png", png), TextureUse::Data).texel(0, 3, 3).x);
    CHECK(loadError(dir.file("absent.png")).find("cannot open") != std::string::npos);
    CHECK(loadError(dir.write("half.png", png.substr(0, png.size() / 2))).find("half.png: ") != std::string::npos);
    CHECK(loadError(dir.write("half.bmp", bmp.substr(0, bmp.size() - 10))).find("truncated") != std::string::npos);
    // PNG headers that claim 70000 x 4 (past our side limit) and 100000 x 100000 (past
    // stb's): IHDR's width and height, big-endian at byte 16.
    std::string wide = png, huge = png;
    const unsigned char w70000[4] = {0x00, 0x01, 0x11, 0x70}, w100000[4] = {0x00, 0x01, 0x86, 0xa0};
    std::memcpy(&wide[16], w70000, 4);
    std::memcpy(&huge[16], w100000, 4);
    std::memcpy(&huge[20], w100000, 4);
    CHECK(loadError(dir.write("wide.png", wide)).find("wide.png: image size 70000x4 is not") != std::string::npos);
    CHECK(loadError(dir.write("huge.png", huge)).find("huge.png: ") != std::string::npos);
    // An RLE TGA header claiming 3855 x 55807 pixels in a 91-byte file (stb would decode
    // 645 MB of zeros past the end; make fuzz found it as a timeout).
    std::string tga("\x00\x00\x0a\x00\x00\x00\x00\x00\x00\x00\x00\x00\x0f\x0f\xff\xd9\x18\x00", 18);
    tga.resize(91, '\x0f');
    CHECK(loadError(dir.write("tall.tga", tga)) ==
          dir.file("tall.tga") + ": the header claims 3855x55807 pixels, more than a file of 91 bytes can hold: "
                                 "damaged or truncated");
    // Every byte of a valid file cut off in turn: errors or images, no crash (sanitizers watch).
    for (size_t n = 0; n < png.size(); n += 7) loadError(dir.write("cut.png", png.substr(0, n)));
}

namespace {

const char* kQuadObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";

}  // namespace

TEST_CASE("OBJ: one image per file, uvs only where textured, missing and bad maps") {
    test::ScratchDir dir;
    dir.write("c.png", encode("png", 2, 2, 1, checker(2)));
    dir.write("bad.png", "not a png");
    dir.write("m.mtl",
              "newmtl a\nKd 0.5 0.5 0.5\nmap_Kd -s 2 3 1 -o 0.5 0.25 0 -clamp on c.png\n"
              "newmtl b\nmap_Kd c.png\nmap_d c.png\ndisp c.png\n"
              "newmtl plain\nKd 0.5 0.5 0.5\n"
              "newmtl lost\nKd 0.25 0.25 0.25\nmap_Kd nowhere.png\n"
              "newmtl broken\nmap_Kd bad.png\n"
              "newmtl shiny\nKd 0.2 0.2 0.2\nKs 0.5 0.5 0.5\nNs 80\nmap_Ns c.png\nmap_Ks c.png\n");
    {
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", std::string(kQuadObj) +
                                       "mtllib m.mtl\nusemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1/1 3/3 4/4\n"
                                       "usemtl plain\nf 1/1 2/2 4/4\n"),
                s, warnings);
        // map_Kd c.png twice and map_d c.png: two images (colour and alpha), not three.
        REQUIRE(s.textures.size() == 2);
        CHECK(s.uvs.size() == 4);
        REQUIRE(s.triangleUvs.size() == 3);
        CHECK(s.triangleUvs[2] == kNoUvs);  // the untextured material's triangle
        const Material& a = s.materials[s.triangles[0].material];
        const Material& b = s.materials[s.triangles[1].material];
        CHECK(a.kd == Spectrum(0.5f));  // the map multiplies Kd
        CHECK(b.kd == Spectrum(1.0f));  // Kd not given: the map alone
        CHECK(a.textures.kd.texture == b.textures.kd.texture);
        CHECK(a.textures.kd.scale == Vec2(2, 3));
        CHECK(a.textures.kd.offset == Vec2(0.5f, 0.25f));
        CHECK(a.textures.kd.clamp);
        CHECK(!b.textures.kd.clamp);
        CHECK(b.textures.alpha.present());
        CHECK(s.textures[b.textures.alpha.texture].use() == TextureUse::Alpha);
        CHECK(!b.textures.ns.present());  // no map_Ns, and no Phong lobe to read it
        bool dispWarned = false;
        for (const std::string& w : warnings) dispWarned = dispWarned || w.find("m.mtl:7: disp is not supported") != std::string::npos;
        CHECK(dispWarned);
        const Features f = detectFeatures(s, LightSet(s));
        CHECK(f.textures);
        CHECK(f.cutouts);
        CHECK((kernelNeeds(f) & kKernelTextures) != 0);
        CHECK(kernelName(kernelNeeds(f)) == "diffuse+area-lights+textures");
    }
    {
        // map_Ns is data (linear, one channel), map_Ks colour: the same file, two images.
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl shiny\nf 1/1 2/2 3/3\n"), s,
                warnings);
        REQUIRE(s.textures.size() == 2);
        const MaterialTextures& t = s.materials[0].textures;
        REQUIRE((t.ns.present() && t.ks.present()));
        CHECK(s.textures[t.ns.texture].use() == TextureUse::Data);
        CHECK(s.textures[t.ks.texture].use() == TextureUse::Colour);
        CHECK(s.materials[0].ns == 80.0f);
    }
    {
        // A vertex with two uvs keeps the per-triangle indices.
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl b\nf 1/1 2/2 3/3\nf 1/2 3/3 4/4\n"), s,
                warnings);
        s.indexUvsByVertex();
        CHECK(!s.uvsByVertex);
        CHECK(s.triangleUvs.size() == 2);
    }
    {
        // A missing map: a warning with its line, and the constant.
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl lost\nf 1/1 2/2 3/3\n"), s,
                warnings);
        CHECK(s.textures.empty());
        CHECK(s.uvs.empty());
        CHECK(s.materials[0].kd == Spectrum(0.25f));
        REQUIRE(!warnings.empty());
        CHECK(warnings.back().find("m.mtl:12: map_Kd 'nowhere.png' not found") != std::string::npos);
    }
    {
        // A map that is there but damaged: an error naming the MTL line and the image.
        Scene s;
        std::vector<std::string> warnings;
        std::string error;
        try {
            loadObj(dir.write("t.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl broken\nf 1/1 2/2 3/3\n"), s,
                    warnings);
        } catch (const InputError& e) {
            error = e.what();
        }
        CHECK(error.find("m.mtl:14: map_Kd: ") != std::string::npos);
        CHECK(error.find("bad.png: ") != std::string::npos);
        CHECK(error.find('\n') == std::string::npos);
    }
    {
        // Texture coordinates without textures are not kept; --explain says so.
        Scene s;
        std::vector<std::string> warnings;
        loadObj(dir.write("t.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl plain\nf 1/1 2/2 3/3\n"), s,
                warnings);
        CHECK(s.uvs.empty());
        CHECK(s.triangleUvs.empty());
        CHECK(s.textures.empty());
        const Features f = detectFeatures(s, LightSet(s));
        CHECK(!f.textures);
        CHECK((kernelNeeds(f) & kKernelTextures) == 0);
        bool omitted = false;
        for (const Omission& o : kernelOmissions(kernelNeeds(f))) omitted = omitted || o.what.find("texture") == 0;
        CHECK(omitted);
    }
}

TEST_CASE("applyTextures: each map multiplies its constant; the rest is copied") {
    Scene s;
    s.textures.emplace_back("rgb", TextureUse::Colour, 1, 1, 3, std::vector<float>{0.5f, 0.25f, 1.0f});
    s.textures.emplace_back("grey", TextureUse::Data, 1, 1, 1, std::vector<float>{0.75f});
    Material base;
    base.name = "a name long enough to be on the heap, not in the string";
    base.kd = Spectrum(0.8f);
    base.ks = Spectrum(0.1f);
    base.ns = 40.0f;
    base.km = Spectrum(0.05f);
    base.ior = -1.0f;
    base.ke = Spectrum(2.0f);
    base.twoSidedEmission = true;
    base.textures.kd.texture = 0;
    base.textures.ns.texture = 1;
    base.textures.ke.texture = 0;
    Material out;
    applyTextures(s, base, Vec2(0.3f, 0.7f), 0.0f, 0.0f, out);
    checkNear(out.kd, Spectrum(0.4f, 0.2f, 0.8f));
    checkNear(out.ks, base.ks);  // no map_Ks
    CHECK(out.ns == doctest::Approx(30.0f));
    checkNear(out.km, base.km);
    CHECK(out.ior == base.ior);
    checkNear(out.ke, Spectrum(1.0f, 0.5f, 2.0f));
    CHECK(out.twoSidedEmission);
    CHECK(out.name.empty());  // not copied: that could allocate per hit
}

namespace {

// The cut-out scene: a ground (kd 0.5, y = 0), a black board at y = 1 over x, z in [-1, 1]
// with an 8 x 8 checker map_d (uv = ((x + 1) / 2, (z + 1) / 2)), and a camera at y = 0.5
// looking straight down with a 90 degree field: it sees the ground over x, z in
// [-0.5, 0.5], 4 x 4 cells of 8 x 8 pixels each, and never the board.
Scene cutOutScene(const test::ScratchDir& dir, const std::string& lightMtl) {
    dir.write("alpha.png", encode("png", 8, 8, 1, checker(8)));
    dir.write("glow.png", encode("png", 2, 2, 3, {255, 64, 0, 0, 255, 128, 30, 30, 255, 255, 255, 255}));
    dir.write("cut.mtl", "newmtl ground\nKd 0.5 0.5 0.5\nnewmtl board\nKd 0 0 0\nmap_d alpha.png\n" + lightMtl);
    const std::string obj =
        "mtllib cut.mtl\n"
        "v -5 0 -5\nv -5 0 5\nv 5 0 5\nv 5 0 -5\n"
        "v -1 1 -1\nv -1 1 1\nv 1 1 1\nv 1 1 -1\n"
        "v -2 2 -2\nv 2 2 -2\nv 2 2 2\nv -2 2 2\n"
        "vt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\n"
        "usemtl ground\nf 1 2 3 4\n"
        "usemtl board\nf 5/1 6/2 7/3 8/4\n" +
        std::string(lightMtl.empty() ? "" : "usemtl light\nf 9/1 10/4 11/3 12/2\n");
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("cut.obj", obj), s, warnings);
    s.camera.eye = Vec3(0.0f, 0.5f, 0.0f);
    s.camera.forward = Vec3(0.0f, -1.0f, 0.0f);
    s.camera.up = Vec3(0.0f, 0.0f, -1.0f);
    s.camera.vfovDegrees = 90.0f;
    s.camera.width = s.camera.height = 32;
    return s;
}

}  // namespace

TEST_CASE("cut-outs: a board's shadow under the sun is its map_d, pixel by pixel") {
    test::ScratchDir dir;
    Scene s = cutOutScene(dir, "");
    // E = pi straight down: an unshadowed ground pixel is kd E / pi = 0.5.
    s.directionalLights.push_back({Vec3(0.0f, -1.0f, 0.0f), Spectrum(kPi)});
    for (const char* integrator : {"pt-mis", "pt-nee"}) {
        CAPTURE(integrator);
        test::RenderJob job;
        job.integrator = integrator;
        job.spp = 2;
        const std::vector<float> rgb = test::renderScene(s, job).film.resolve();
        int wrong = 0;
        for (int py = 0; py < 32; ++py)
            for (int px = 0; px < 32; ++px) {
                // The pixel's ground point, and the board's texel above it (row 0 the top, v = 1).
                const float x = 0.5f * ((px + 0.5f) / 16.0f - 1.0f), z = -0.5f * (1.0f - (py + 0.5f) / 16.0f);
                const int i = int((x + 1.0f) * 4.0f), j = int((1.0f - (z + 1.0f) * 0.5f) * 8.0f);
                const float expected = (i + j) % 2 ? 0.0f : 0.5f;  // opaque texels are 255 where i + j is odd
                wrong += std::fabs(rgb[3 * (size_t(py) * 32 + px)] - expected) > 1e-4f;
            }
        CHECK(wrong == 0);
    }
}

TEST_CASE("cut-outs and a textured emitter: light sampling and BSDF sampling agree per pixel") {
    test::ScratchDir dir;
    // A 4 x 4 panel at y = 2 facing down, its emission a 2 x 2 colour map times Ke 2.
    const Scene s = cutOutScene(dir, "newmtl light\nKd 0 0 0\nKe 2 2 2\nmap_Ke glow.png\n");
    Scene small = s;
    small.camera.width = small.camera.height = 16;
    std::vector<Film> byMethod[2];
    const char* methods[2] = {"pt-nee", "pt-bsdf"};
    for (int m = 0; m < 2; ++m) {
        test::RenderJob job;
        job.integrator = methods[m];
        job.spp = 16;
        job.threads = 2;
        job.seed = 1 + 100 * uint64_t(m);
        byMethod[m] = test::renderBatches(small, job, 16);
    }
    test::checkQuadrantsAgree(test::mergedFilm(byMethod[0]), test::mergedFilm(byMethod[1]), "pt-nee against pt-bsdf");
    test::checkImagesAgree(test::meanOfBatches(byMethod[0]), test::meanOfBatches(byMethod[1]),
                           "pt-nee against pt-bsdf, per pixel");
}

TEST_CASE("filtering: a distant checkerboard renders to its mean, a near one stays sharp") {
    test::ScratchDir dir;
    // A checker of 2 x 2 cells of 8 x 8 texels (linear 0 and 1), repeated 4096 times over
    // a 2 km plane: a cell is 24 cm.
    dir.write("c.png", encode("png", 16, 16, 1, checker(16, 8)));
    dir.write("p.mtl", "newmtl floor\nKd 1 1 1\nmap_Kd -s 4096 4096 1 c.png\n");
    Scene s;
    std::vector<std::string> warnings;
    loadObj(dir.write("p.obj",
                      "mtllib p.mtl\nv -1000 0 -1000\nv -1000 0 1000\nv 1000 0 1000\nv 1000 0 -1000\n"
                      "vt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\nusemtl floor\nf 1/1 2/2 3/3 4/4\n"),
            s, warnings);
    // Under a white sky a diffuse plane's radiance is its kd exactly, sample by sample
    // (pt-bsdf: the cosine-sampled ray always escapes, weight kd).
    s.background = Spectrum(1.0f);
    s.camera.eye = Vec3(0.0f, 1.0f, 0.0f);
    s.camera.forward = Vec3(0.0f, -0.2f, -1.0f);
    s.camera.vfovDegrees = 40.0f;
    s.camera.width = s.camera.height = 32;
    test::RenderJob job;
    job.integrator = "pt-bsdf";
    job.spp = 2;
    const test::Rendered rendered = test::renderScene(s, job);
    const std::vector<float> rgb = rendered.film.resolve();
    // The horizon is at row 7; rows 8 to 11 see the plane from 34 to 10 m away, where a
    // pixel spans 10 to 60 cells (along the view).
    for (int py = 8; py < 12; ++py)
        for (int px = 0; px < 32; ++px) {
            CAPTURE(py);
            CAPTURE(px);
            CHECK(rgb[3 * (size_t(py) * 32 + px)] == doctest::Approx(0.5).epsilon(0.1));
        }
    // The bottom row is 2 m away, about 5 pixels a cell: the pattern shows.
    float lo = 1.0f, hi = 0.0f;
    for (int px = 0; px < 32; ++px) {
        lo = std::min(lo, rgb[3 * (31 * 32 + size_t(px))]);
        hi = std::max(hi, rgb[3 * (31 * 32 + size_t(px))]);
    }
    CHECK(lo < 0.2f);
    CHECK(hi > 0.8f);
    // The texture kernel gives the generic kernel's image, bit for bit; and so do uvs
    // indexed by vertex (12 bytes a triangle fewer).
    test::RenderJob generic = job;
    generic.integratorSettings.forceGeneric = true;
    CHECK(test::renderScene(s, generic).film.rawSums() == rendered.film.rawSums());
    s.indexUvsByVertex();
    CHECK(s.uvsByVertex);
    CHECK(s.triangleUvs.empty());
    CHECK(test::renderScene(s, job).film.rawSums() == rendered.film.rawSums());
}

TEST_CASE("textured scenes: the same image for any tile size, with camera packets or without") {
    std::vector<std::string> warnings;
    Scene s;
    loadObj("scenes/textured.obj", s, warnings);
    s.camera.eye = Vec3(0.0f, 1.5f, -6.0f);
    s.camera.width = 24;
    s.camera.height = 16;
    test::RenderJob job;
    job.spp = 2;
    const std::vector<uint64_t> reference = test::renderScene(s, job).film.rawSums();
    test::RenderJob single = job;
    single.cameraPackets = false;
    CHECK(test::renderScene(s, single).film.rawSums() == reference);
    test::RenderJob tiled = job;
    tiled.tile = 5;
    tiled.threads = 2;
    CHECK(test::renderScene(s, tiled).film.rawSums() == reference);
}

TEST_CASE("textured instances: the image of the same meshes placed by mesh lines; texels in the fingerprint") {
    test::ScratchDir dir;
    dir.write("c.png", encode("png", 8, 8, 1, checker(8, 2)));
    dir.write("holes.png", encode("png", 4, 4, 1, checker(4)));
    dir.write("m.mtl",
              "newmtl board\nKd 0.8 0.6 0.4\nmap_Kd c.png\nmap_d holes.png\n"
              "newmtl glow\nKe 3 3 3\nmap_Ke c.png\n");
    dir.write("board.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl board\nf 1/1 2/2 3/3 4/4\n");
    dir.write("glow.obj", std::string(kQuadObj) + "mtllib m.mtl\nusemtl glow\nf 1/1 2/2 3/3 4/4\n");
    // Two cut-out boards and a textured lamp above them (emitting: flattened when loaded).
    auto scene = [&](const std::string& keyword) {
        return test::placedScene(dir, keyword,
                                 "camera eye 0.5 0.6 -3 target 0.5 0.5 0 fov 50\nfilm 24 24\nmaterial white kd 0.7\n"
                                 "quad -3 -0.5 -3  -3 -0.5 3  3 -0.5 3  3 -0.5 -3 white\n",
                                 {"board.obj scale 0.8 rotate 0 1 0 20 translate -0.4 0 0",
                                  "board.obj rotate 1 0 0 -30 translate 0.6 -0.2 0.5",
                                  "glow.obj scale 1.5 rotate 1 0 0 90 translate -0.2 2 -0.5"});
    };
    const Scene inst = scene("instance");
    const Scene flat = scene("mesh");
    REQUIRE(inst.instances.size() == 2);
    CHECK(inst.instancesFlattened == 1);
    CHECK(inst.textures.size() == 2);  // the prototypes' images, moved to the scene
    const size_t lampTriangle = inst.triangles.size() - 1;
    CHECK(inst.hasUvs(lampTriangle));   // flattened with its uvs
    test::RenderJob job;
    job.spp = 4;
    job.threads = 2;
    test::checkScenesAgree(flat, inst, job, 1001, "textured instances against mesh lines");

    // Another image of the same size changes the fingerprint (a checkpoint of one would
    // not resume with the other).
    Fingerprint before, after;
    addToFingerprint(before, inst);
    dir.write("c.png", encode("png", 8, 8, 1, checker(8, 4)));
    addToFingerprint(after, scene("instance"));
    CHECK(before.value() != after.value());
}
