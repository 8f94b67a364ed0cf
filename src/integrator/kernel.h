// The compile-time feature masks the path tracers (integrator/path.cpp) are
// instantiated for. A kernel compiled without a feature leaves that code out; the
// renderer runs the smallest instantiation whose mask covers what the scene needs, chosen
// once when the integrator is made. The generic kernel (every feature) remains, and every
// kernel gives the generic one's image bit for bit (tests/features_test.cpp).
#pragma once
#include <string>
#include <vector>

#include "scene/features.h"

namespace rt {

enum KernelFeature : unsigned {
    kKernelFullBsdf = 1u << 0,       // Phong, mirror or glass lobes: the general Bsdf; else DiffuseBsdf
    kKernelDeltaOrBackground = 1u << 1,  // point, directional or background lights (else area lights only)
    kKernelLightChoice = 1u << 2,    // not exactly one light: a light is selected per shadow ray
    kKernelMicrofacet = 1u << 3,     // GGX lobes (MicrofacetBsdf), on top of the general Bsdf: needs kKernelFullBsdf
    kKernelTextures = 1u << 4,       // some material has a texture: uvs, ray cones, maps, cut-outs
};
constexpr unsigned kGenericKernel =
    kKernelFullBsdf | kKernelDeltaOrBackground | kKernelLightChoice | kKernelMicrofacet | kKernelTextures;

// Whether a mask is a kernel: the microfacet lobes only come with the general Bsdf.
constexpr bool isKernel(unsigned kernel) { return !(kernel & kKernelMicrofacet) || (kernel & kKernelFullBsdf); }

// The features this build's kernels are compiled with: all of them, unless a build for a
// small target leaves some out (make KERNEL_FEATURES=MASK, bench/README.md). Only the
// kernels within it are instantiated; a scene that needs more is refused.
#ifndef RT_KERNEL_FEATURES
#define RT_KERNEL_FEATURES 31
#endif
constexpr unsigned kRequestedKernelFeatures = (RT_KERNEL_FEATURES) & kGenericKernel;
constexpr unsigned kCompiledKernelFeatures =
    isKernel(kRequestedKernelFeatures) ? kRequestedKernelFeatures : kRequestedKernelFeatures & ~kKernelMicrofacet;

// The features of features' scene that a path-tracing kernel must have.
unsigned kernelNeeds(const Features& features);

// "generic", or what the kernel leaves out joined by '+' ("diffuse+area-lights+one-light"),
// then "+textures" when it has textures (so kernels of untextured scenes keep their
// names); "untextured" for the generic kernel without textures.
std::string kernelName(unsigned kernel);

// What of `needs` this build's kernels leave out, joined by "; " (empty when covered).
std::string missingKernelFeatures(unsigned needs);

// What a kernel leaves out, and why (the scene's reason), for render --explain.
std::vector<Omission> kernelOmissions(unsigned kernel);

// What a method without path-tracing kernels (whitted, distributed, ...) does with a scene's
// GGX lobes, which only MicrofacetBsdf renders: it sees them smooth (Bsdf's fallback).
Omission microfacetFallback(const std::string& integrator);

// What a method that does not sample lights (IntegratorInfo::samplesLights) leaves out.
std::vector<Omission> lightSamplingOmissions(const std::string& integrator, const Features& features);

}  // namespace rt
