#include "integrator/kernel.h"

namespace rt {

namespace {

struct FeatureText {
    KernelFeature feature;
    const char* nameWithout;  // in kernelName when the feature is left out (textures: see kernelName)
    Omission omission;
    unsigned within = 0;      // the feature this one builds on: without that one, the name says enough
};

const FeatureText kFeatureTexts[] = {
    {kKernelFullBsdf, "diffuse",
     {"Phong, mirror and glass lobes (lobe choice, Phong axis, Fresnel)", "every material is diffuse only"}},
    {kKernelDeltaOrBackground, "area-lights",
     {"point, directional and background light paths", "the lights are area emitters only"}},
    {kKernelLightChoice, "one-light", {"light selection per shadow ray", "the scene has exactly one light"}},
    {kKernelMicrofacet, "smooth",
     {"GGX microfacet lobes (rough mirror, rough glass, metallic-roughness)", "no material is rough or metallic-roughness"},
     kKernelFullBsdf},
    {kKernelTextures, nullptr,
     {"texture lookups, ray cones and alpha cut-outs", "no material has a texture map"}},
};

}  // namespace

unsigned kernelNeeds(const Features& f) {
    unsigned needs = 0;
    if (f.glossy || f.specular()) needs |= kKernelFullBsdf;
    if (f.deltaLights() || f.background || f.environment) needs |= kKernelDeltaOrBackground;
    if (f.lightCount != 1) needs |= kKernelLightChoice;
    if (f.microfacet) needs |= kKernelMicrofacet | kKernelFullBsdf;
    if (f.textures) needs |= kKernelTextures;
    return needs;
}

std::string kernelName(unsigned kernel) {
    std::string name;
    for (const FeatureText& t : kFeatureTexts)
        if (t.nameWithout && !(kernel & t.feature) && (kernel & t.within) == t.within)
            name += (name.empty() ? "" : "+") + std::string(t.nameWithout);
    if (!(kernel & kKernelTextures)) return name.empty() ? "untextured" : name;
    return name.empty() ? "generic" : name + "+textures";
}

std::string missingKernelFeatures(unsigned needs) {
    std::string missing;
    for (const FeatureText& t : kFeatureTexts)
        if (needs & t.feature & ~kCompiledKernelFeatures) missing += (missing.empty() ? "" : "; ") + t.omission.what;
    return missing;
}

std::vector<Omission> kernelOmissions(unsigned kernel) {
    std::vector<Omission> out;
    for (const FeatureText& t : kFeatureTexts)
        if (!(kernel & t.feature)) out.push_back(t.omission);
    return out;
}

Omission microfacetFallback(const std::string& integrator) {
    return {"GGX microfacet lobes",
            integrator + " renders a rough km as the smooth mirror or glass and a metallic-roughness material "
                         "as its diffuse kd (only pt-mis, pt-nee and pt-bsdf render them)"};
}

std::vector<Omission> lightSamplingOmissions(const std::string& integrator, const Features& f) {
    std::vector<Omission> out{{"light sampling (shadow rays toward lights)",
                               integrator + " counts light only where its paths hit an emitter"}};
    if (f.deltaLights())
        out.push_back({"point and directional lights",
                       "no path of " + integrator + " can hit them: they add nothing to the image"});
    return out;
}

}  // namespace rt
