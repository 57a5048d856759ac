# bad: run.duration is "fast" (line 5, col 13, the quote; libfyaml marks col 14)
model: ../../models/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
run:
  duration: "fast"
