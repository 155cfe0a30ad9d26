# The video module: Tracker project reader, camera model, colour / motion
# tracking. OpenCV stays inside: no OpenCV type in a public header.
add_library(crashlab_video
  calibration.cc
  camera.cc
  container_time.cc
  markers.cc
  morphology.cc
  render.cc
  tag_alignment.cc
  trk.cc
  trz.cc
  trk_export.cc
  marks_frame.cc
  # Tracking (video/tracker.h), one stage a file (video/tracker_internal.h).
  tracker.cc
  clip.cc
  image_check.cc
  frame_reader.cc
  search_windows.cc
  marker_color.cc
  color_detector.cc
  aruco_detector.cc
  motion_detector.cc
  appearance_detector.cc
  appearance_start.cc
  track_overlay.cc
  floor_mapping.cc
  tracks_csv.cc
  # Key frames for the report page (video/key_frames.h).
  key_frames.cc
)
add_library(crashlab::video ALIAS crashlab_video)
# Public headers (installed as include/crashlab/video/); the others are internal.
target_sources(crashlab_video PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR} FILES
    calibration.h camera.h clip.h floor_mapping.h geometry.h key_frames.h markers.h render.h
    tracker.h trk.h
    marks_frame.h trk_export.h trz.h)
set_target_properties(crashlab_video PROPERTIES EXPORT_NAME video)
target_compile_features(crashlab_video PUBLIC cxx_std_20)
target_link_libraries(crashlab_video
  PUBLIC crashlab::core
  PRIVATE Threads::Threads PkgConfig::LIBAVFORMAT opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d opencv_video opencv_aruco
          pugixml::pugixml JPEG::JPEG
          crashlab_build_flags)
