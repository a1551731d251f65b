base: ideal
psd:
  sigma: 0.002
  fold_back: true
wheels: {slip: 0.02, diameter_error: -0.004}
camera:
  lighting: 0.3
  exposure_time: 0.01
