// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reads x, y, z from a PCD file with float fields, ASCII or binary. Written here rather than
// taken from PCL because the benchmark's real Livox scans (../shared/data/pointclouds/
// livox_mlcc) say "WIDTH 0 / HEIGHT 0", which PCL's reader rejects; only the POINTS count and
// the field layout matter for a plain point list. "binary_compressed" (LZF, fields stored one
// after another) is decompressed with liblzf; users link it (see tests/bench/CMakeLists.txt).
#include <Eigen/Core>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <liblzf/lzf.h>

namespace flyco::bench {

inline bool read_pcd_xyz(const std::string& path, std::vector<Eigen::Vector3f>& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::vector<std::string> fields;
  std::vector<int> sizes;
  std::size_t points = 0;
  std::string data, line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "FIELDS") {
      for (std::string f; s >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; s >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (std::string t; s >> t;)
        if (t != "F") {
          error = path + ": only float fields are supported";
          return false;
        }
    } else if (key == "POINTS") {
      s >> points;
    } else if (key == "DATA") {
      s >> data;
      break;
    }
  }
  if (fields.size() != sizes.size() || fields.size() < 3 || fields[0] != "x" || fields[1] != "y" || fields[2] != "z") {
    error = path + ": expected float fields starting with x y z";
    return false;
  }
  std::size_t stride = 0;
  for (int sz : sizes) stride += std::size_t(sz);
  out.clear();
  out.reserve(points);
  if (data == "binary") {
    std::vector<char> record(stride);
    for (std::size_t i = 0; i < points && in.read(record.data(), std::streamsize(stride)); ++i) {
      float xyz[3];
      std::memcpy(xyz, record.data(), sizeof xyz);
      out.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  } else if (data == "ascii") {
    for (std::size_t i = 0; i < points && std::getline(in, line); ++i) {
      std::istringstream s(line);
      float x, y, z;
      if (s >> x >> y >> z) out.emplace_back(x, y, z);
    }
  } else if (data == "binary_compressed") {
    std::uint32_t sizes_on_disk[2] = {0, 0};  // compressed, uncompressed
    if (!in.read(reinterpret_cast<char*>(sizes_on_disk), sizeof sizes_on_disk) || sizes_on_disk[1] < points * stride) {
      error = path + ": truncated or inconsistent compressed header";
      return false;
    }
    std::vector<char> packed(sizes_on_disk[0]), plain(sizes_on_disk[1]);
    if (!in.read(packed.data(), std::streamsize(packed.size())) ||
        lzf_decompress(packed.data(), unsigned(packed.size()), plain.data(), unsigned(plain.size())) != plain.size()) {
      error = path + ": compressed data is truncated or corrupt";
      return false;
    }
    // Field-major: all x, then all y, then all z (each field `points` values long).
    const std::size_t sx = std::size_t(sizes[0]), sy = std::size_t(sizes[1]);
    for (std::size_t i = 0; i < points; ++i) {
      float xyz[3];
      std::memcpy(&xyz[0], plain.data() + i * 4, 4);
      std::memcpy(&xyz[1], plain.data() + points * sx + i * 4, 4);
      std::memcpy(&xyz[2], plain.data() + points * (sx + sy) + i * 4, 4);
      out.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
  } else {
    error = path + ": DATA " + data + " is not supported";
    return false;
  }
  if (out.size() != points) {
    error = path + ": truncated, " + std::to_string(out.size()) + " of " + std::to_string(points) + " points";
    return false;
  }
  return true;
}

}  // namespace flyco::bench
