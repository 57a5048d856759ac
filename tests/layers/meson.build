# The core's layers point one way (docs/hacking.md, Layout), checked twice.
# At build time: each layer's library is linked whole (every object of it)
# into a program with only the layers below it, so a call upward or into a
# sibling room is an undefined reference and the build fails.  As a test:
# check_layers.py reads every #include of src/ and the symbols the layers'
# archives take from each other, and is shown failing on bad ones.
layer_links = []
foreach name, l : fs_layers
  layer_links += executable('layer-link-' + name, 'layer_link.c',
    link_whole : l[0], dependencies : l[1])
endforeach
test('layers', find_program('python3'),
  args : [files('check_layers.py'), meson.project_source_root(),
          meson.project_build_root() / 'src', find_program('nm').full_path()],
  depends : layer_links, suite : 'unit', timeout : 120)
