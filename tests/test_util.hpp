// Shared helpers for the softao tests.
#pragma once
#include <memory>
#include <string>

#include "softao/context.hpp"

namespace softao::test {

// A context with `threads` threads on the requested SIMD path (aborts the test on failure).
std::unique_ptr<Context> make_context(int threads, SimdRequest simd = SimdRequest::kAuto);
// A fresh path under the build tree's test scratch folder.
std::string temp_path(const std::string& name);
bool file_exists(const std::string& path);

}  // namespace softao::test
