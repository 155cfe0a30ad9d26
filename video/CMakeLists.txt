# The video module (camera model, renderer, calibration, tracking) lands with
# the "Footage" issue.
