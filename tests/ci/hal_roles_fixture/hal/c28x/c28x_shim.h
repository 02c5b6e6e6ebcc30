/* the shim, private */
