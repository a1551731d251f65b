# A recipe for `mbl plan` (application A2): find the box and the target, push the box into the
# target zone, drive back to where the plan started. Each step starts with what the steps before
# it knew (the world memory: where the box and the target were seen, the explorer's map).
steps:
  - module: find_box
    time_limit_s: 400
  - module: push_box
    on_failure: retry
    retries: 1
    time_limit_s: 600
  - module: return_to_start
    time_limit_s: 600
