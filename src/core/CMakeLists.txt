# sources of the core module are added to libstv here
