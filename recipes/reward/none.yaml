# No reward: episodes are measured by their metrics only.
name: none
