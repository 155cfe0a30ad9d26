# The estimation module (motion-model fits, impact and momentum analysis) lands
# with the "Reconstruction" issue.
