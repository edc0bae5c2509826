/* absorber.c: placeholder */
