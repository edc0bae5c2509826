# sources of the report module are added to libstv here
