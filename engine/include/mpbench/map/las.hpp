#pragma once
// LAS point clouds (airborne and terrestrial LiDAR), versions 1.0 - 1.4, point data record
// formats 0 - 10, read as written in the ASPRS "LAS Specification" (R15 for 1.4): the public
// header block, the point records at `offset_to_point_data`, each coordinate an int32 turned
// into metres by `X * x_scale + x_offset`, and the 64-bit point count of LAS 1.4. Debian ships
// no LAS library, hence this reader. LAZ (LASzip-compressed LAS) is refused by name: its point
// records are an arithmetic-coded stream this reader does not decode.
//
// Nothing the header claims is trusted: the point count times the record length must fit in
// the bytes present (checked in 64 bits) before anything is allocated, and the count must not
// exceed `max_points`.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"

namespace mpb {

struct LasHeader {
  int version_major = 1;
  int version_minor = 2;
  int point_format = 0;      // 0 - 10
  int record_length = 0;     // bytes per point record (the format's minimum, or more)
  uint32_t header_size = 0;  // bytes of the public header block
  uint32_t offset_to_points = 0;
  uint32_t vlr_count = 0;
  uint64_t point_count = 0;  // the legacy 32-bit count, or LAS 1.4's 64-bit one
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // as the header states them
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

struct LasReadOptions {
  // ASPRS classification codes to leave out, e.g. 2 (ground), 7 (low noise), 18 (high noise).
  // Formats 0 - 5 store the class in 5 bits (0 - 31), formats 6 - 10 in a full byte.
  std::vector<int> drop_classes;
  // Refused above this, before allocating (the admission limit max_cloud_points).
  uint64_t max_points = AdmissionLimits{}.max_cloud_points;
};

// The smallest point record of a format (ASPRS table of point data record formats).
int las_min_record_length(int point_format);

// Validates the header against the bytes present; "parse" errors name what is wrong.
Result<LasHeader> read_las_header(std::string_view bytes);

struct LasCloud {
  LasHeader header;
  std::vector<Eigen::Vector3d> points;  // in metres, after scale and offset; dropped classes out
  uint64_t dropped = 0;                 // points left out by the classification filter
};
Result<LasCloud> read_las(std::string_view bytes, const LasReadOptions& options = {});

}  // namespace mpb
