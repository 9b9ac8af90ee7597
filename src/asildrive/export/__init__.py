"""A recorded run in the field's log formats (``asildrive export``)."""
