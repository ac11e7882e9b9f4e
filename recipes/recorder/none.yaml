# Record nothing (metrics.json and snapshots are still written).
name: none
