int frames;
