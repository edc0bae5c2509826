/* optimize.c: placeholder */
