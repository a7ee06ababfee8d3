#include "envs/faces/face_registry.h"

#include "envs/faces/compensation_face.h"
#include "envs/faces/tuning_face.h"

namespace barn {

const std::vector<FaceEntry>& Faces() {
  static const std::vector<FaceEntry> faces = {
      {"tuning", "barn_gym/Tuning-v0", "1 Hz planner-parameter tuning (one step = 1 s)", TuningSpec,
       [](const ConfigMap& config) -> std::unique_ptr<EnvFace> {
         return std::make_unique<TuningFace>(config);
       }},
      {"compensation", "barn_gym/Compensation-v0",
       "50 Hz feedback compensation (5-step tracking episodes of 0.02 s steps)", CompensationSpec,
       [](const ConfigMap& config) -> std::unique_ptr<EnvFace> {
         return std::make_unique<CompensationFace>(config);
       }},
  };
  return faces;
}

const FaceEntry* FindFace(const std::string& name) {
  for (const FaceEntry& face : Faces()) {
    if (face.name == name) return &face;
  }
  return nullptr;
}

std::string FaceNames() {
  std::string names;
  for (const FaceEntry& face : Faces()) names += (names.empty() ? "" : ", ") + face.name;
  return names;
}

}  // namespace barn
