# Every kernel compiled to SPIR-V at build time and embedded (see cmake/CelkitShaders.cmake).
celkit_add_shaders(celkit_shaders
  conv_rows.comp
  conv_cols.comp
  log_rows.comp
  log_cols.comp
  upsample4x.comp
  log_negative_mask.comp
)
