/*
 * layer_link.c - the program each layer's library is linked whole into,
 * with only the libraries of the layers below it (tests/layers/meson.build):
 * a call from the layer to one above it, or to a sibling room, is then an
 * undefined reference and the build fails.  It does nothing when run.
 */
int main(void)
{
	return 0;
}
