// A face's info value by its key, for the face tests (the info is an ordered list of
// key-value pairs, packed by position on the wire).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "envs/faces/env_face.h"

namespace barn::test {

template <class T>
T InfoAt(const Info& info, const std::string& key) {
  for (const auto& [name, value] : info) {
    if (name == key) return std::get<T>(value);
  }
  ADD_FAILURE() << "no info '" << key << "'";
  return T{};
}

}  // namespace barn::test
