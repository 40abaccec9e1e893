# FlightRecorder nodelet (docs/recorder.md). Base file: presets and ~overrides may only set these
# keys. The topic list is empty here on purpose: a preset (config/flight_recorder_vehicle.yaml,
# config/flight_recorder_world.yaml) or ~topics must say what to record.
flight_recorder:
  bag_file: ""                 # ~bag_file usually sets it; must end in .bag
  queue_capacity: 65536        # messages between the callbacks and the writer thread (~3 MB)
  subscriber_queue_size: 1000  # roscpp's queue per topic (10 s at 100 Hz while a manager stalls)
  writer_batch: 256            # messages written per lock of the queue
  compression: none            # none | lz4 | bz2
  chunk_threshold: 65536       # bytes per bag chunk: a crash (no close) loses at most the open one
  topics: []                   # [{topic: NAME, type: PKG/MSG}, ...] or ["NAME:PKG/MSG", ...]
