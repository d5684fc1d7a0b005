"""Python side of trav_costmap: the shared class table, the network (model, config, export),
and the training tools."""
