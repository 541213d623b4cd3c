// Host-side parameter files: QGroundControl .params load/save on top of the library's pure text
// functions, and the Markdown reference generated from the parameter table (docs/parameters.md).
#pragma once

#include <string>

#include "fullact/parameters/Parameters.hpp"

namespace fullact::board {

struct [[nodiscard]] ParamFileResult {
  bool ok{true};
  std::string error;  // "path:line: problem (NAME)" on failure
  size_t applied{0};
};

// Reads a .params file and applies it all or nothing (see loadParamsText).
ParamFileResult loadParamFile(ParameterStore& store, const std::string& path,
                              const ParamLoadOptions& options = ParamLoadOptions{});

// Same, from text already in memory; `origin` names it in error messages.
ParamFileResult loadParamString(ParameterStore& store, const std::string& text,
                                const std::string& origin,
                                const ParamLoadOptions& options = ParamLoadOptions{});

std::string paramsToString(const ParameterStore& store,
                           const ParamWriteOptions& options = ParamWriteOptions{});

ParamFileResult saveParamFile(const ParameterStore& store, const std::string& path,
                              const ParamWriteOptions& options = ParamWriteOptions{});

// The parameter reference in Markdown, grouped as PX4's parameter reference.
std::string renderParameterDocs();

}  // namespace fullact::board
