// Snapshots of a 2D column as CSV (frames.csv): one row per grain per frame,
// SI units in the header, what the column figure (plots/snapshots.gp) draws.
//   frame,time_s,id,x_m,y_m,radius_m,vx_m_s,vy_m_s,omega_rad_s,fx_n,fy_n,contacts,plate_y_m
// frame counts from 0; fx, fy the total contact force on the grain (gravity
// excluded); contacts the grains and walls it touches (0: in flight);
// plate_y_m the plate's level then (the wall named "plate"; empty if none).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "shakedem/observe/frame.hpp"

namespace shakedem {

inline constexpr const char* kFramesCsvHeader =
    "frame,time_s,id,x_m,y_m,radius_m,vx_m_s,vy_m_s,omega_rad_s,fx_n,fy_n,contacts,plate_y_m";

// The rows of one frame (no header).
std::string frame_csv_rows(const Frame& f, int frame_index);

// What a frames.csv holds, per frame: its time, how many grains, how many in flight.
struct FrameDigest {
  int frame = 0;
  double time_s = 0;
  int grains = 0;
  int in_flight = 0;  // grains with no contact
  double top_y_m = 0;  // highest grain centre [m]
};
// Reads a frames.csv written by shakedem; ParameterError naming the file and line otherwise.
std::vector<FrameDigest> read_frames_csv(const std::filesystem::path& path);

}  // namespace shakedem
