// The structure of a MAT v5 file checked before matio reads it.
//
// matio trusts the sizes a file declares: a dimensions element of 4 GB in a struct field of a
// 22 kB file makes it allocate 8 GB (found by fuzz_recording_mat). checkMatStructure walks
// every element of the file with bounded reads (compressed variables inflated as a stream) and
// refuses one whose declared sizes do not fit the bytes that hold it: each sub-element inside
// its parent, dimensions >= 0 and at least two, a cell's or struct's elements each with its
// tag, a numeric or char array's data at least as many bytes as its elements need.
#pragma once

#include <string>

namespace ehss::io {

// Throws std::invalid_argument "PATH: byte OFFSET: REASON" (the offset of the element in the
// file; for a compressed variable, of the compressed element plus the offset inside its
// inflated bytes) for a file matio must not be given.
void checkMatStructure(const std::string& path);

}  // namespace ehss::io
