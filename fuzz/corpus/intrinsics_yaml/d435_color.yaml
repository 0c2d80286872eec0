# Intel RealSense D435 colour stream, 640x480 (factory calibration)
width: 640
height: 480
fx: 615.3
fy: 615.6
cx: 326.9
cy: 240.1
distortion: [0.0, 0.0, 0.0, 0.0, 0.0]
