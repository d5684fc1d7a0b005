"""Python side of trav_costmap: the shared class table, and (in later parts) the network, the data
set reader, training and export."""
