"""Push demonstrations from TAMP: record the scripted push inside solved block tasks, relabel, prune, store."""
