openapi: 3.1.0
info:
  title: Lookout
  version: 0.1.0
paths: {}
