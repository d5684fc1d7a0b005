"""trav_costmap: Python side of the traversability costmap (model, export, training tools)."""
