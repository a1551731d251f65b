# mixed.yaml: a plan of goal-modules in two vocabularies, which MBL refuses (docs/extending.md)
steps:
  - module: visit_posts
  - module: return_to_start
