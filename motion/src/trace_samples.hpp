#pragma once

#include <string>
#include <vector>

#include "graspless/motion/trace.hpp"

// The samples of a trace file, written straight to text. They are nearly all of a trace, and
// building them as a JSON document first cost a tenth of a replay.
namespace graspless::motion {

// Nine significant digits keep the file a third of its full-precision size and are far below
// what the physics resolves. compact(compact(x)) == compact(x).
double compact(double value);

// Appends the samples as the elements of a JSON array (without the brackets), each object's keys
// in alphabetical order. Every number reads back as the double that was written: a trace read
// from its file writes the same text again, so its digest is the same.
void append_samples_text(const std::vector<TraceSample>& samples, std::string& out);

}  // namespace graspless::motion
