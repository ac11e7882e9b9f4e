# @package _global_
# Table 2: APS-Net on the 50 stored pants test tasks.
task:
  category: pants
