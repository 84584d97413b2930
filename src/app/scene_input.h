#pragma once
// Loading what a scene command needs, once, in one place.
#include "app/commands.h"
#include "config/scene.h"
#include "config/scene_mesh.h"

namespace rbc::app {

inline config::Scene load(const SceneArgs& a) {
  return a.scene.empty() ? config::default_scene(a.overrides) : config::load_scene(a.scene, a.overrides);
}

}  // namespace rbc::app
