// The white furnace (lecture sec. 4): a scene whose image is known exactly, for tests
// and benchmarks.
#pragma once
#include "scene/scene.h"

namespace rt {

// The camera (90 degree field of view, size x size pixels) at the centre of a closed
// sphere of radius 1 whose inside has material `inside`, emission made two-sided. With a
// diffuse albedo rho and emission Le, every ray sees L = Le / (1 - rho) (the Neumann
// series of a constant), and every camera ray meets the sphere at normal incidence.
Scene furnaceSphere(Material inside, int size);

}  // namespace rt
