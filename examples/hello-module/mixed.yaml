# mixed.yaml: a plan of goal-modules in two vocabularies (docs/extending.md): visit the posts with
# posts.mbt, then drive back to the start with MBL's own navigation and its own table
steps:
  - module: visit_posts
  - module: return_to_start
