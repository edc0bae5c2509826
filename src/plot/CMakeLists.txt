# sources of the plot module are added to libstv here
