// placed.h: snapshot's view of instances and meshes: the surfaces of every octree and mesh they
// place, moved into the world by their transforms (nested ones too) and appended to the scene's
// own, with a replacing modifier's material. The preview draws them as any other surface; light
// sources inside an instance light nothing, as in qsrpict and stock.
#pragma once
#include "rtrace_core/scene.h"

#include <cstddef>
#include <string>

namespace rt {
namespace snap {

// Appends the placed surfaces to scene.surfaces (their index numbered on) and returns how many
// surfaces the scene had of its own (the ones that may light). At most `limit` surfaces are added:
// past it the rest are left out and *warning says so.
size_t place_instances(Scene& scene, size_t limit, std::string* warning);

} // namespace snap
} // namespace rt
