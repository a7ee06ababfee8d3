#include "envs/faces/face_registry.h"

#include <gtest/gtest.h>

#include <regex>
#include <set>

namespace barn {
namespace {

TEST(FaceRegistryTest, EveryFaceMakesWhatItsSpecDeclares) {
  std::set<std::string> names, ids;
  for (const FaceEntry& face : Faces()) {
    EXPECT_TRUE(names.insert(face.name).second) << face.name;
    EXPECT_TRUE(ids.insert(face.env_id).second) << face.env_id;
    // gymnasium ids: namespace/Name-vN.
    EXPECT_TRUE(std::regex_match(face.env_id, std::regex("barn_gym/[A-Z][A-Za-z]*-v[0-9]+")))
        << face.env_id;
    const FaceSpec spec = face.spec({{"world_set", std::string("gen:0:2")}});
    EXPECT_EQ(spec.name, face.name);
    const std::unique_ptr<EnvFace> env = face.make({{"world_set", std::string("gen:0:2")}});
    EXPECT_EQ(env->spec().name, face.name);
    EXPECT_EQ(env->spec().observation.size(), spec.observation.size());
    Observation obs;
    Info info;
    env->Reset(1, {}, &obs, &info);
    ASSERT_EQ(obs.size(), spec.observation.size());
    for (size_t k = 0; k < obs.size(); ++k)
      EXPECT_EQ(static_cast<int64_t>(obs[k].size()), spec.observation[k].size()) << face.name;
    EXPECT_THROW(env->LoadPolicy("no_such_role", nullptr), std::invalid_argument);
    EXPECT_EQ(FindFace(face.name), &face);
  }
  EXPECT_EQ(FaceNames(), "tuning, compensation");
  EXPECT_EQ(FindFace("no_such_face"), nullptr);
}

TEST(FaceRegistryTest, BadConfigsAreNamedByTheSpecAndTheFactory) {
  for (const FaceEntry& face : Faces()) {
    EXPECT_THROW(face.spec({{"no_such_key", 1.0}}), std::invalid_argument) << face.name;
    EXPECT_THROW(face.make({{"no_such_key", 1.0}}), std::invalid_argument) << face.name;
  }
}

}  // namespace
}  // namespace barn
