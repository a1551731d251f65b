# tour.yaml: a two-step plan of hello-module's goal-modules (hello-mbl plan tour.yaml posts.sim --rules posts.mbt)
steps:
  - module: visit_posts
    time_limit_s: 120
  - module: return_to_red
    on_failure: retry
