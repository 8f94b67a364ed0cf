// Fingerprint of everything in a Scene that affects its image.
#pragma once
#include "core/fingerprint.h"
#include "scene/scene.h"

namespace rt {

void addToFingerprint(Fingerprint& fp, const Scene& scene);

}  // namespace rt
