# Viewer tests: the page in a browser (browser/, label viewer).
add_subdirectory(browser)
