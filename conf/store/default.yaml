# The run database (a directory or a pyarrow-filesystem URI) and the tables a run writes.
root: finds-db
sweep_id: single
tables: [runs, events, history, channels, failures, sensor_params, navigator_params]
