#include "worlds/world_set.h"

#include <stdexcept>

#include "worlds/barn_dataset.h"
#include "worlds/world_generator.h"

namespace barn {
namespace {

[[noreturn]] void Invalid(const std::string& name, const std::string& what) {
  throw std::invalid_argument("world set '" + name + "': " + what);
}

uint64_t ParseUnsigned(const std::string& text, const std::string& name, const std::string& what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 19) {
    Invalid(name, what + " must be a non-negative integer, got '" + text + "'");
  }
  return std::stoull(text);
}

// A set's COUNT: a number of worlds in [1, 1000000].
int ParseCount(const std::string& text, const std::string& name) {
  const uint64_t count = ParseUnsigned(text, name, "COUNT");
  if (count < 1 || count > 1000000) Invalid(name, "COUNT must be in [1, 1000000]");
  return static_cast<int>(count);
}

}  // namespace

WorldSet WorldSet::Parse(const std::string& name, const std::optional<std::string>& data_dir) {
  WorldSet set;
  set.name_ = name;
  if (name == "default") {
    set.gen_seed_ = kDefaultWorldSeed;
    set.gen_count_ = kDefaultWorldCount;
    return set;
  }
  if (name.rfind("gen:", 0) == 0) {
    const std::string rest = name.substr(4);
    const size_t colon = rest.find(':');
    if (colon == std::string::npos) Invalid(name, "expected gen:SEED:COUNT");
    set.gen_seed_ = ParseUnsigned(rest.substr(0, colon), name, "SEED");
    set.gen_count_ = ParseCount(rest.substr(colon + 1), name);
    return set;
  }
  if (name.rfind("dyna:", 0) == 0) {
    std::vector<std::string> parts;
    size_t start = 5;
    while (true) {
      const size_t colon = name.find(':', start);
      parts.push_back(
          name.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
    if (!parts.empty() && (parts.back() == "linear" || parts.back() == "spline")) {
      set.law_ = ParseMotionLaw(parts.back());
      parts.pop_back();
    }
    if (!parts.empty() && parts[0] == "all" && (parts.size() == 1 || parts.size() == 3)) {
      uint64_t seed = 0;
      int count = 20;
      if (parts.size() == 3) {
        seed = ParseUnsigned(parts[1], name, "SEED");
        count = ParseCount(parts[2], name);
      }
      for (DynaLevel level : {DynaLevel::kEasy, DynaLevel::kMedium, DynaLevel::kHard})
        set.dyna_.push_back({level, seed, count});
      return set;
    }
    if (parts.size() != 3)
      Invalid(name, "expected dyna:LEVEL:SEED:COUNT[:linear] or dyna:all[:SEED:COUNT][:linear]");
    DynaLevel level;
    try {
      level = ParseDynaLevel(parts[0]);
    } catch (const std::invalid_argument& error) {
      Invalid(name, error.what());
    }
    set.dyna_.push_back({level, ParseUnsigned(parts[1], name, "SEED"), ParseCount(parts[2], name)});
    return set;
  }
  if (name.rfind("barn:", 0) == 0) {
    set.is_barn_ = true;
    const std::string which = name.substr(5);
    if (which == "all") {
      for (int i = 0; i < kBarnWorldCount; ++i) set.barn_indices_.push_back(i);
    } else if (which == "test") {
      for (int i = 0; i < kBarnWorldCount; i += 6) set.barn_indices_.push_back(i);
    } else if (which == "train") {
      for (int i = 0; i < kBarnWorldCount; ++i) {
        if (i % 6 != 0) set.barn_indices_.push_back(i);
      }
    } else if (which == "val") {
      // Every fifth training world (the first of each run of five between test worlds):
      // spread over the difficulty order as the test set is.
      for (int i = 1; i < kBarnWorldCount; i += 6) set.barn_indices_.push_back(i);
    } else if (which == "fit") {
      for (int i = 0; i < kBarnWorldCount; ++i) {
        if (i % 6 != 0 && i % 6 != 1) set.barn_indices_.push_back(i);
      }
    } else {
      size_t start = 0;
      while (start <= which.size()) {
        const size_t comma = std::min(which.find(',', start), which.size());
        const uint64_t index = ParseUnsigned(which.substr(start, comma - start), name,
                                             "a BARN world index (or all, test, train, val, fit)");
        if (index >= static_cast<uint64_t>(kBarnWorldCount)) {
          Invalid(name, "BARN world index " + std::to_string(index) + " is outside 0..299");
        }
        set.barn_indices_.push_back(static_cast<int>(index));
        start = comma + 1;
      }
    }
    if (!data_dir) {
      Invalid(name,
              "needs the BARN dataset, the folder with world_N.world files "
              "(jackal_helper/worlds/BARN of the BARN challenge repository): give it as "
              "data_dir (an env's kwarg or config value), --data DIR (barn-eval, "
              "barn-worlds) or $BARN_DATA_DIR");
    }
    BarnDataset check(*data_dir);  // fails early, naming the directory, if it is not a dataset
    set.data_dir_ = *data_dir;
    return set;
  }
  Invalid(name,
          "unknown set; expected barn:all, barn:test, barn:train, barn:val, barn:fit, "
          "barn:N[,M...], "
          "gen:SEED:COUNT, dyna:LEVEL:SEED:COUNT[:linear], dyna:all[:SEED:COUNT][:linear] or "
          "default");
}

int WorldSet::size() const {
  if (is_barn_) return static_cast<int>(barn_indices_.size());
  if (!dyna_.empty()) {
    int total = 0;
    for (const DynaPart& part : dyna_) total += part.count;
    return total;
  }
  return gen_count_;
}

std::pair<const WorldSet::DynaPart*, int> WorldSet::DynaAt(int position) const {
  for (const DynaPart& part : dyna_) {
    if (position < part.count) return {&part, position};
    position -= part.count;
  }
  throw std::out_of_range("world position outside the set");  // WorldId checked the range
}

std::string WorldSet::WorldId(int position) const {
  if (position < 0 || position >= size()) {
    throw std::out_of_range("world " + std::to_string(position) + " is outside set '" + name_ +
                            "' of " + std::to_string(size()) + " worlds");
  }
  if (is_barn_) return "barn:" + std::to_string(barn_indices_[position]);
  if (!dyna_.empty()) {
    const auto [part, index] = DynaAt(position);
    return DynaWorldId(part->level, part->seed, index, law_);
  }
  return "gen:" + std::to_string(gen_seed_) + ":" + std::to_string(position);
}

World WorldSet::Load(int position) const {
  WorldId(position);  // bounds check with a clear message
  if (is_barn_) return BarnDataset(data_dir_).Load(barn_indices_[position]);
  if (!dyna_.empty()) {
    const auto [part, index] = DynaAt(position);
    return GenerateDynaWorld(part->level, part->seed, index, law_);
  }
  return GeneratedWorldModel(gen_seed_, position);
}

World GeneratedWorldModel(uint64_t seed, int index) {
  const GeneratedWorld generated = GenerateBarnWorld(seed, static_cast<uint64_t>(index));
  return MakeBarnWorld("gen:" + std::to_string(seed) + ":" + std::to_string(index), generated.grid,
                       generated.path);
}

}  // namespace barn
