# @package _global_
# Table 2: APS-Net on the 50 stored skirt test tasks.
task:
  category: skirt
