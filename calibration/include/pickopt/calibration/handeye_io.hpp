#pragma once
// Readers for recorded hand–eye pose pairs. Every reader returns PosePair{flange_in_base, marker_in_camera} in
// metres and checks each pose (finite, rotation block orthonormal with det +1 to 1e-6, last row 0 0 0 1, unit
// quaternion to 1e-3); the rotation is then re-projected onto SO(3). Errors are InputError with file and line.
//
// Formats:
//  * MoveIt `pose_samples.json` (moveit_calibration): [[eef_wrt_world, object_wrt_sensor], ...], each a 4x4
//    row-major matrix as nested arrays [[r00,r01,r02,t0],...] (a flat array of 16 is accepted too).
//  * camodocal OpenCV FileStorage YAML: `T1_i` (base -> end effector) and `T2_i` (camera -> marker) for
//    i = 0, 1, ..., each `!!opencv-matrix` with rows: 4, cols: 4, data: [16 numbers, row-major]; `frameCount`
//    when present must match. The leading `%YAML:1.0` directive (not valid YAML 1.2) is stripped.
//  * CSV, comma-separated, '#' comments and blank lines ignored, numbers in metres, quaternions Hamilton (x,y,z,w):
//    - one row per pair, header required, columns in any order:
//        [t,]fx,fy,fz,fqx,fqy,fqz,fqw,mx,my,mz,mqx,mqy,mqz,mqw
//      f* = flange pose in the base frame, m* = marker pose in the camera frame, t = optional timestamp (ignored);
//    - two streams (robot file + camera file), each with the header
//        t,x,y,z,qx,qy,qz,qw   (t optional; without a header 8 columns are read in this order, 7 as x..qw)
//      rows are paired by order (row k of one file with row k of the other), so both need the same row count.
// Detection: .json -> MoveIt, .yml/.yaml -> OpenCV YAML, .csv/.txt -> CSV; otherwise by content ('[' -> JSON,
// '%YAML' or a T1_0 key -> YAML, else CSV).
#include <string>
#include <vector>

#include "pickopt/calibration/handeye.hpp"

namespace pickopt::calibration {

enum class PoseFileFormat { MoveItJson, OpenCvYaml, Csv };

PoseFileFormat detect_pose_file_format(const std::string& path);

/// Read pairs from one file, or from a robot stream and a camera stream (CSV only) when `camera_stream` is given.
/// `camera_stream_where` is where the caller takes the camera stream from (e.g. a command-line option): its key is
/// named in the hints of stream errors (a lone stream, a second file with a non-CSV first one).
std::vector<PosePair> read_pose_pairs(const std::string& path, const std::string& camera_stream = {},
                                      const InputError::Where& camera_stream_where = {});

std::vector<PosePair> read_moveit_pose_samples(const std::string& path);
std::vector<PosePair> read_opencv_pose_pairs(const std::string& path);
std::vector<PosePair> read_csv_pose_pairs(const std::string& path, const InputError::Where& camera_stream_where = {});
std::vector<PosePair> read_csv_pose_streams(const std::string& robot_path, const std::string& camera_path,
                                            const InputError::Where& camera_stream_where = {});

/// One 4x4 `!!opencv-matrix` node `key` of an OpenCV FileStorage YAML file (e.g. camodocal's CalibratedTransform.yml).
Eigen::Isometry3d read_opencv_transform(const std::string& path, const std::string& key);

}  // namespace pickopt::calibration
