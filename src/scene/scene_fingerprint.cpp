#include "scene/scene_fingerprint.h"

namespace rt {

namespace {

void addVec(Fingerprint& fp, const Vec3& v) {
    fp.add(v.x);
    fp.add(v.y);
    fp.add(v.z);
}

}  // namespace

void addToFingerprint(Fingerprint& fp, const Scene& s) {
    for (size_t count : {s.materials.size(), s.positions.size(), s.normals.size(), s.triangles.size(),
                         s.spheres.size(), s.pointLights.size(), s.directionalLights.size()})
        fp.add(uint64_t(count));
    for (const Material& m : s.materials) {
        addVec(fp, m.kd);
        addVec(fp, m.ks);
        fp.add(m.ns);
        addVec(fp, m.km);
        fp.add(m.ior);
        addVec(fp, m.ke);
        fp.add(m.twoSidedEmission);
        // Only where they change the image, so that smooth scenes keep their fingerprints.
        if (m.microfacet()) {
            fp.add(m.roughness);
            fp.add(m.metallic);
        }
    }
    for (const Vec3& p : s.positions) addVec(fp, p);
    for (const PackedNormal& n : s.normals) fp.add(n.bits);
    for (size_t t = 0; t < s.triangles.size(); ++t) {
        for (int i = 0; i < 3; ++i) {
            fp.add(s.triangles[t].v[i]);
            fp.add(s.normalIndices(t)[i]);
        }
        fp.add(s.triangles[t].material);
    }
    for (const Sphere& sp : s.spheres) {
        addVec(fp, sp.center);
        fp.add(sp.radius);
        fp.add(sp.material);
    }
    for (const PointLight& l : s.pointLights) {
        addVec(fp, l.position);
        addVec(fp, l.intensity);
    }
    for (const DirectionalLight& l : s.directionalLights) {
        addVec(fp, l.direction);
        addVec(fp, l.irradiance);
    }
    if (!s.textures.empty() || !s.uvs.empty()) {  // untextured scenes keep their fingerprints
        for (const Material& m : s.materials) {
            fp.add(m.textures.bumpMultiplier);
            fp.add(m.textures.normalScale);
            for (const TextureRef* ref : m.textures.refs()) {
                fp.add(ref->texture);
                fp.add(ref->scale.x);
                fp.add(ref->scale.y);
                fp.add(ref->offset.x);
                fp.add(ref->offset.y);
                fp.add(ref->clamp);
                fp.add(ref->channel);
            }
        }
        for (const Vec2& uv : s.uvs) {
            fp.add(uv.x);
            fp.add(uv.y);
        }
        fp.add(s.uvsByVertex);
        for (size_t t = 0; t < s.triangles.size(); ++t)
            for (size_t j = 0; j < 3; ++j) fp.add(s.hasUvs(t) ? s.uvIndices(t)[j] : kNoUv);
        for (const Texture& t : s.textures) {
            fp.add(uint64_t(t.use()));
            fp.add(t.width());
            fp.add(t.height());
            for (int y = 0; y < t.height(); ++y)
                for (int x = 0; x < t.width(); ++x) addVec(fp, t.texel(0, x, y));
        }
    }
    if (!s.instances.empty()) {  // scenes without them keep their fingerprints
        fp.add(uint64_t(s.prototypes.size()));
        for (const std::shared_ptr<const Scene>& prototype : s.prototypes) addToFingerprint(fp, *prototype);
        fp.add(uint64_t(s.instances.size()));
        for (const Instance& instance : s.instances) {
            fp.add(instance.prototype);
            fp.add(instance.material);
            for (int c = 0; c < 3; ++c) addVec(fp, instance.toWorld.linear[c]);
            addVec(fp, instance.toWorld.translation);
        }
    }
    addVec(fp, s.background);
    if (!s.environment.empty()) {  // scenes without one keep their fingerprints
        const EnvironmentMap& e = s.environment;
        fp.add(e.width());
        fp.add(e.height());
        fp.add(e.rotationDegrees());
        for (size_t i = 0; i < size_t(e.width()) * e.height(); ++i) addVec(fp, e.texel(i));
    }
    const Camera& c = s.camera;
    addVec(fp, c.eye);
    addVec(fp, c.forward);
    addVec(fp, c.up);
    fp.add(c.vfovDegrees);
    fp.add(c.lensRadius);
    fp.add(c.focusDistance);
    fp.add(c.width);
    fp.add(c.height);
}

}  // namespace rt
