// Checks a .pcd or .ply file's header before a reader sees it. PCL's readers trust the header: an
// empty file, a file that is not a point cloud at all, or a header that promises more data than the
// file holds can crash them (a segmentation fault with no message). This check reads the header
// alone and says, in one sentence naming the file, what is wrong. ROS-free and PCL-free.
//
// PCD (PCL's format, versions 0.5 to 0.7): comment lines start with '#'; FIELDS, SIZE, TYPE,
// (COUNT), WIDTH, HEIGHT, (VIEWPOINT), POINTS, DATA, in that order, DATA last. Checked: every
// line before DATA is one of these keys; FIELDS, SIZE, TYPE and COUNT list as many entries; SIZE is
// 1, 2, 4 or 8 and TYPE I, U or F; WIDTH × HEIGHT = POINTS; DATA is ascii, binary or
// binary_compressed; a binary body holds POINTS × the point's bytes; a compressed one holds the
// sizes it announces.
// PLY: the first line is "ply", a "format" line names ascii, binary_little_endian or
// binary_big_endian, and "end_header" closes the header.
#pragma once

#include <cstddef>
#include <string>

namespace trav_costmap {

struct CloudFileHeader {
  std::size_t points = 0;  ///< points the header announces (PLY: the vertex element's count)
  std::string data;        ///< PCD: ascii, binary or binary_compressed; PLY: the format's name
};

/// Reads and checks the header of a .pcd or .ply file (by its extension).
/// @throw std::invalid_argument naming the file and what is wrong: missing, unreadable, empty, not a
///        point cloud file of that kind, a header inconsistent with itself, or a body shorter than
///        the header announces.
CloudFileHeader checkCloudFileHeader(const std::string& path);

}  // namespace trav_costmap
