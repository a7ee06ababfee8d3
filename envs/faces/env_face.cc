#include "envs/faces/env_face.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "envs/episode/episode_render.h"

namespace barn {

EnvFace::EnvFace() = default;
EnvFace::~EnvFace() = default;

Image EnvFace::Render() {
  const NavigationEpisode* current = episode();
  if (!current) throw std::invalid_argument("render: the env was never reset");
  if (!renderer_) renderer_ = std::make_unique<EpisodeRenderer>();
  return renderer_->Render(*current);
}

WorldPicker::WorldPicker(const std::string& world_set, const std::optional<std::string>& data_dir)
    : set_(WorldSet::Parse(world_set, data_dir)) {}

const World& WorldPicker::Pick(Random& random, const ResetOptions& options) {
  int position;
  if (options.world_index) {
    position = *options.world_index;
    if (position < 0 || position >= set_.size()) {
      throw std::invalid_argument("world_index " + std::to_string(position) +
                                  " is outside the set '" + set_.name() + "' of " +
                                  std::to_string(set_.size()) + " worlds");
    }
  } else {
    position = static_cast<int>(random.Below(static_cast<uint64_t>(set_.size())));
  }
  auto it = cache_.find(position);
  if (it == cache_.end()) it = cache_.emplace(position, set_.Load(position)).first;
  return it->second;
}

std::vector<float> CheckedAction(const std::vector<float>& action, size_t size) {
  if (action.size() != size) {
    throw std::invalid_argument("action must have " + std::to_string(size) + " values, got " +
                                std::to_string(action.size()));
  }
  std::vector<float> clipped(size);
  for (size_t i = 0; i < size; ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument("action[" + std::to_string(i) + "] is not finite (" +
                                  std::to_string(action[i]) + ")");
    }
    clipped[i] = std::clamp(action[i], -1.0f, 1.0f);
  }
  return clipped;
}

void CheckInfoAgainstSpec(const FaceSpec& spec, const Info& info) {
  if (info.size() != spec.info.size()) {
    throw std::logic_error("face '" + spec.name + "' gives " + std::to_string(info.size()) +
                           " info entries, its spec lists " + std::to_string(spec.info.size()));
  }
  for (size_t k = 0; k < info.size(); ++k) {
    const ArraySpec& entry = spec.info[k];
    const auto& [key, value] = info[k];
    const std::string where = "face '" + spec.name + "' info entry " + std::to_string(k);
    if ("info:" + key != entry.key)
      throw std::logic_error(where + " is '" + key + "', its spec says '" + entry.key + "'");
    bool fits = false;
    if (entry.dtype == DType::kString) {
      fits = std::holds_alternative<std::string>(value);
    } else if (entry.dtype == DType::kBool) {
      fits = std::holds_alternative<bool>(value);
    } else if (const auto* list = std::get_if<std::vector<double>>(&value)) {
      fits = static_cast<int64_t>(list->size()) == entry.size();
    } else {
      fits = std::holds_alternative<double>(value) && entry.size() == 1;
    }
    if (!fits) {
      throw std::logic_error(where + " ('" + key + "') does not hold a " + DTypeName(entry.dtype) +
                             " of size " + std::to_string(entry.size()));
    }
  }
}

}  // namespace barn
